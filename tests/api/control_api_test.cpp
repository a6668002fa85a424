// Status, mode, jog, recenter, look and fixate over loopback, and every error path they have.
#include <chrono>
#include <cmath>
#include <thread>

#include <gtest/gtest.h>

#include "api/api_fixture.hpp"

namespace vergence::testing {
namespace {

using nlohmann::json;

class ControlApi : public SharedServerTest {
 protected:
  static void setMode(const std::string& mode) {
    ASSERT_EQ(request(port(), "PUT", "/api/mode", json{{"mode", mode}}).status, 200);
  }
  static double angle(const json& status, const std::string& joint) {
    return status["servos"][joint]["angle_deg"].get<double>();
  }
};

TEST_F(ControlApi, StatusHasTheContractFields) {
  const JsonReply reply = request(port(), "GET", "/api/status");
  ASSERT_EQ(reply.status, 200);
  EXPECT_EQ(reply.headers.find("Content-Type")->second, "application/json");
  const json& s = reply.body;
  for (const char* key : {"mode", "converged", "frame", "loop_hz", "depth_mm", "fixation_mm", "servos", "faces"}) {
    EXPECT_TRUE(s.contains(key)) << key;
  }
  EXPECT_TRUE(s["mode"].is_string());
  EXPECT_TRUE(s["converged"].is_boolean());
  EXPECT_TRUE(s["depth_mm"].is_null() || s["depth_mm"].is_number());
  for (const char* joint : {"pan", "tilt", "left", "right"}) {
    EXPECT_TRUE(s["servos"][joint]["position_qus"].is_number_integer()) << joint;
    EXPECT_TRUE(s["servos"][joint]["angle_deg"].is_number()) << joint;
  }
  EXPECT_TRUE(s["faces"].contains("left") && s["faces"].contains("right"));
  EXPECT_FALSE(s["modes"].empty());
}

TEST_F(ControlApi, FrameCounterGrows) {
  const auto first = request(port(), "GET", "/api/status").body["frame"].get<std::uint64_t>();
  EXPECT_TRUE(waitForStatus(port(), [&](const json& s) { return s["frame"].get<std::uint64_t>() > first; }));
}

TEST_F(ControlApi, ModeSwitchesAndReportsIt) {
  for (const std::string mode : {"manual", "gradual", "geometric", "fuzzy", "pursuit"}) {
    const JsonReply reply = request(port(), "PUT", "/api/mode", json{{"mode", mode}});
    ASSERT_EQ(reply.status, 200) << reply.raw;
    EXPECT_EQ(reply.body["mode"], mode);
    EXPECT_EQ(request(port(), "GET", "/api/status").body["mode"], mode);
  }
}

TEST_F(ControlApi, BadModeIsRefusedNamingTheValidOnes) {
  const JsonReply reply = request(port(), "PUT", "/api/mode", json{{"mode", "sideways"}});
  EXPECT_EQ(reply.status, 400);
  EXPECT_EQ(reply.body["error"], "bad value");
  const std::string detail = reply.body["detail"];
  for (const char* mode : {"gradual", "geometric", "fuzzy", "pursuit", "manual"}) EXPECT_NE(detail.find(mode), std::string::npos) << detail;
  EXPECT_EQ(request(port(), "PUT", "/api/mode", json{{"mode", 3}}).status, 400);
  EXPECT_EQ(request(port(), "PUT", "/api/mode", json::object()).status, 400);
}

TEST_F(ControlApi, BadBodiesAre400) {
  EXPECT_EQ(request(port(), "PUT", "/api/mode", std::optional<std::string>("{not json")).status, 400);
  EXPECT_EQ(request(port(), "PUT", "/api/mode", std::optional<std::string>("[1, 2]")).status, 400);
  const JsonReply empty = request(port(), "POST", "/api/jog", std::optional<std::string>(""));
  EXPECT_EQ(empty.status, 400);
  EXPECT_EQ(empty.body["error"], "bad body");
}

TEST_F(ControlApi, JogMovesTheJointInManualMode) {
  setMode("manual");
  ASSERT_EQ(request(port(), "POST", "/api/recenter").status, 200);
  const JsonReply reply = request(port(), "POST", "/api/jog", json{{"joint", "pan"}, {"delta_deg", 2.0}});
  ASSERT_EQ(reply.status, 200) << reply.raw;
  EXPECT_TRUE(waitForStatus(port(), [&](const json& s) { return std::abs(angle(s, "pan") - 2.0) < 0.05; }));
  ASSERT_EQ(request(port(), "POST", "/api/jog", json{{"joint", "left"}, {"delta_deg", -1.0}}).status, 200);
  EXPECT_TRUE(waitForStatus(port(), [&](const json& s) { return std::abs(angle(s, "left") + 1.0) < 0.05; }));
}

TEST_F(ControlApi, JogIsAConflictInAnAutomaticMode) {
  for (const char* mode : {"geometric", "fuzzy", "pursuit"}) {
    setMode(mode);
    const JsonReply reply = request(port(), "POST", "/api/jog", json{{"joint", "tilt"}, {"delta_deg", 1.0}});
    EXPECT_EQ(reply.status, 409) << mode;
    EXPECT_TRUE(reply.body["error"].is_string());
    EXPECT_TRUE(reply.body["detail"].is_string());
  }
}

TEST_F(ControlApi, JogRefusesBadJointsAndNumbers) {
  setMode("manual");
  JsonReply reply = request(port(), "POST", "/api/jog", json{{"joint", "elbow"}, {"delta_deg", 1.0}});
  EXPECT_EQ(reply.status, 400);
  EXPECT_NE(reply.body["detail"].get<std::string>().find("pan"), std::string::npos);
  reply = request(port(), "POST", "/api/jog", json{{"joint", "pan"}, {"delta_deg", "NaN"}});
  EXPECT_EQ(reply.status, 400);
  EXPECT_NE(reply.body["detail"].get<std::string>().find("delta_deg"), std::string::npos);
  reply = request(port(), "POST", "/api/jog", std::optional<std::string>(R"({"joint": "pan", "delta_deg": 1e999})"));
  EXPECT_EQ(reply.status, 400);
  EXPECT_EQ(request(port(), "POST", "/api/jog", json{{"joint", "pan"}}).status, 400);
}

TEST_F(ControlApi, RecenterPutsEveryJointAtNeutral) {
  setMode("manual");
  ASSERT_EQ(request(port(), "POST", "/api/jog", json{{"joint", "right"}, {"delta_deg", 3.0}}).status, 200);
  const JsonReply reply = request(port(), "POST", "/api/recenter");
  ASSERT_EQ(reply.status, 200) << reply.raw;
  const Config config = apiTestConfig();
  EXPECT_TRUE(waitForStatus(port(), [&](const json& s) {
    for (Joint joint : kAllJoints) {
      if (s["servos"][jointName(joint)]["position_qus"] != config.servos.joint(joint).neutral_qus) return false;
    }
    return true;
  }));
}

TEST_F(ControlApi, LookAtAPointTurnsTheHeadInManualMode) {
  setMode("manual");
  const JsonReply reply = request(port(), "POST", "/api/look", json{{"point_mm", {{"x", 200}, {"y", 0}, {"z", 800}}}});
  ASSERT_EQ(reply.status, 200) << reply.raw;
  // 200 mm to the right at 800 mm: the head pans right (positive), about atan(200/800) = 14 deg.
  EXPECT_TRUE(waitForStatus(port(), [&](const json& s) { return angle(s, "pan") > 10 && angle(s, "pan") < 18; }));
}

TEST_F(ControlApi, LookAtAPixelTurnsTowardIt) {
  setMode("manual");
  ASSERT_EQ(request(port(), "POST", "/api/recenter").status, 200);
  const JsonReply reply = request(port(), "POST", "/api/look",
                                  json{{"eye", "left"}, {"pixel", {{"x", 300}, {"y", 120}}}, {"depth_mm", 600}});
  ASSERT_EQ(reply.status, 200) << reply.raw;
  EXPECT_TRUE(waitForStatus(port(), [&](const json& s) { return angle(s, "pan") > 2; }));  // right of centre
}

TEST_F(ControlApi, LookIsAConflictInAnAutomaticModeAndChecksItsBody) {
  setMode("gradual");
  EXPECT_EQ(request(port(), "POST", "/api/look", json{{"point_mm", {{"x", 0}, {"y", 0}, {"z", 500}}}}).status, 409);
  setMode("manual");
  JsonReply reply = request(port(), "POST", "/api/look", json{{"point_mm", {{"x", 0}, {"z", 500}}}});
  EXPECT_EQ(reply.status, 400);
  EXPECT_NE(reply.body["detail"].get<std::string>().find("point_mm.y"), std::string::npos);
  EXPECT_EQ(request(port(), "POST", "/api/look", json{{"eye", "middle"}, {"pixel", {{"x", 1}, {"y", 1}}}}).status, 400);
  EXPECT_EQ(request(port(), "POST", "/api/look", json{{"eye", "left"}}).status, 400);
  EXPECT_EQ(request(port(), "POST", "/api/look", json{{"eye", "left"}, {"pixel", {{"x", 1}, {"y", 1}}}, {"depth_mm", -4}}).status, 400);
}

TEST_F(ControlApi, FixateIsAConflictOutsideGeometricModeAndFixatesInIt) {
  setMode("manual");
  JsonReply reply = request(port(), "POST", "/api/fixate");
  EXPECT_EQ(reply.status, 409);
  EXPECT_NE(reply.body["detail"].get<std::string>().find("manual"), std::string::npos) << reply.raw;
  // On command only, so that the fixation counted below is this request's and no other.
  ASSERT_EQ(request(port(), "PATCH", "/api/config", json{{"control", {{"geometric_trigger", "on_command"}}}}).status, 200);
  setMode("geometric");
  ASSERT_TRUE(waitForStatus(port(), [](const json& s) { return !s["faces"]["left"].is_null() && !s["faces"]["right"].is_null(); }))
      << "the face ahead is in view of both eyes";
  const auto before = request(port(), "GET", "/api/status").body["fixations"].get<std::uint64_t>();
  reply = request(port(), "POST", "/api/fixate");
  EXPECT_EQ(reply.status, 200) << reply.raw;
  EXPECT_EQ(reply.body["mode"], "geometric");
  EXPECT_TRUE(waitForStatus(port(), [&](const json& s) { return s["fixations"].get<std::uint64_t>() > before; }));
  ASSERT_EQ(request(port(), "PATCH", "/api/config", json{{"control", {{"geometric_trigger", "continuous"}}}}).status, 200);
}

TEST_F(ControlApi, DepthHistoryHoldsTheReadingsOfTheFaceAhead) {
  setMode("geometric");
  ASSERT_TRUE(waitForStatus(port(), [](const json& s) { return s["converged"].get<bool>(); }, 400));
  json samples;
  for (int i = 0; i < 100 && samples.empty(); ++i) {
    samples = request(port(), "GET", "/api/depth").body["samples"];
    if (samples.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_FALSE(samples.empty()) << "a converged head has depth readings";
  double previous_time = -1;
  for (const json& sample : samples) {
    ASSERT_TRUE(sample["depth_mm"].is_number()) << sample;
    EXPECT_GT(sample["depth_mm"].get<double>(), 0) << sample;
    EXPECT_GE(sample["time_s"].get<double>(), previous_time) << "oldest first";
    previous_time = sample["time_s"].get<double>();
  }
  // The simulated face is 600 mm ahead (apiTestConfig): the newest reading says so.
  const double truth = request(port(), "GET", "/api/sim").body["true_depth_mm"].get<double>();
  EXPECT_NEAR(samples.back()["depth_mm"].get<double>(), truth, 0.05 * truth) << samples.back();
}

}  // namespace
}  // namespace vergence::testing

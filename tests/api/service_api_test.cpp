// Config, health, metrics, OpenAPI, the simulation endpoints and the generic error paths
// (404, 405 with Allow, 413, 503) over loopback.
#include "vergence/build_paths.hpp"
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <set>
#include <thread>

#include <gtest/gtest.h>

#include "api/api_fixture.hpp"
#include "api/test_rigs.hpp"

namespace vergence::testing {
namespace {

using nlohmann::json;

class ServiceApi : public SharedServerTest {};

std::string detailOf(const JsonReply& reply) { return reply.body.value("detail", std::string()); }

TEST_F(ServiceApi, ConfigIsTheEffectiveConfiguration) {
  const JsonReply reply = request(port(), "GET", "/api/config");
  ASSERT_EQ(reply.status, 200);
  EXPECT_EQ(reply.body["cameras"]["width"], 320);
  EXPECT_EQ(reply.body["servos"]["joints"]["pan"]["neutral_qus"], 5984);
  EXPECT_TRUE(reply.body["control"]["mode"].is_string());
}

// The loop applies a patch, not only the echo: a model baseline 6 % longer than the simulated
// head's real 100 mm makes every triangulated depth about 6 % longer, and putting it back undoes it.
TEST_F(ServiceApi, ConfigPatchChangesRunTimeParametersAndTheLoopAppliesThem) {
  const double truth = request(port(), "GET", "/api/sim").body["true_depth_mm"].get<double>();
  const auto depthRatio = [&](const json& s) { return s["depth_mm"].is_number() ? s["depth_mm"].get<double>() / truth : 0.0; };
  ASSERT_TRUE(waitForStatus(port(), [&](const json& s) { return s["converged"].get<bool>() && std::abs(depthRatio(s) - 1) < 0.02; }, 400))
      << "converged on the face at its true depth first";
  JsonReply reply = request(port(), "PATCH", "/api/config",
                            json{{"control", {{"converge_tolerance_px", 3.5}}}, {"rig", {{"baseline_mm", 106.0}}}});
  ASSERT_EQ(reply.status, 200) << reply.raw;
  EXPECT_EQ(reply.body["control"]["converge_tolerance_px"], 3.5);
  reply = request(port(), "GET", "/api/config");
  EXPECT_EQ(reply.body["control"]["converge_tolerance_px"], 3.5);
  EXPECT_EQ(reply.body["rig"]["baseline_mm"], 106.0);
  EXPECT_TRUE(waitForStatus(port(), [&](const json& s) { return depthRatio(s) > 1.03; }, 400))
      << "the depth follows the patched baseline";
  ASSERT_EQ(request(port(), "PATCH", "/api/config", json{{"rig", {{"baseline_mm", 100.0}}}, {"control", {{"converge_tolerance_px", 2.0}}}}).status, 200);
  EXPECT_TRUE(waitForStatus(port(), [&](const json& s) { return std::abs(depthRatio(s) - 1) < 0.02; }, 400))
      << "and back with it";
}

TEST_F(ServiceApi, ConfigPatchIsValidatedLikeTheFile) {
  JsonReply reply = request(port(), "PATCH", "/api/config", json{{"rig", {{"baseline_mm", -5}}}});
  EXPECT_EQ(reply.status, 400);
  EXPECT_NE(detailOf(reply).find("rig.baseline_mm"), std::string::npos) << detailOf(reply);
  reply = request(port(), "PATCH", "/api/config", json{{"detector", {{"colour", "blue"}}}});
  EXPECT_EQ(reply.status, 400);
  EXPECT_NE(detailOf(reply).find("colour"), std::string::npos) << detailOf(reply);
  reply = request(port(), "PATCH", "/api/config", json{{"http", {{"port", 9999}}}});
  EXPECT_EQ(reply.status, 400);
  EXPECT_NE(detailOf(reply).find("http.port"), std::string::npos) << detailOf(reply);
  EXPECT_EQ(request(port(), "PATCH", "/api/config", std::optional<std::string>("nope")).status, 400);
  EXPECT_EQ(request(port(), "GET", "/api/config").body["http"]["port"], 0);
  // A section that is not an object where one belongs, or removed, is a 400 naming it (the
  // check of the fixed keys once threw on these: a 500).
  for (const json& patch : {json{{"rig", 5}}, json{{"cameras", nullptr}}, json{{"http", "open"}}, json{{"state", json::array()}}}) {
    reply = request(port(), "PATCH", "/api/config", patch);
    EXPECT_EQ(reply.status, 400) << patch << ": " << reply.raw;
    EXPECT_NE(detailOf(reply).find(patch.begin().key()), std::string::npos) << patch << ": " << detailOf(reply);
  }
}

// Health once the loop cycles and the servo watchdog does not hold it: on a machine under
// heavy load a full-frame search can take longer than the watchdog's 0.5 s, and health is then
// rightly down for a moment.
JsonReply healthOfACyclingLoop(int port) {
  JsonReply reply;
  for (int i = 0; i < 100; ++i) {  // bounded: the watchdog may trip again between the two requests
    reply = request(port, "GET", "/api/health");
    if (reply.status != 503 || reply.body["checks"]["loop"]["state"] != "down") break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return reply;
}

// A healthy simulated head is "ok" with no reasons. At 5 fps the loop check (under half the
// camera rate is degraded) has ten times the margin a loaded machine needs.
TEST(Health, AHealthyHeadIsOkWithNoReasons) {
  Config config = apiTestConfig();
  config.cameras.fps = 5;
  auto app = startApp(config);
  ASSERT_TRUE(waitForStatus(app->port(), [](const json& s) { return s["frame"].get<std::uint64_t>() >= 10; }, 400));
  const JsonReply reply = healthOfACyclingLoop(app->port());
  ASSERT_EQ(reply.status, 200) << reply.raw;
  EXPECT_EQ(reply.body["state"], "ok") << reply.raw;
  EXPECT_EQ(reply.body["reasons"], json::array()) << reply.raw;
  for (const char* check : {"cameras", "servos", "loop", "http"}) {
    EXPECT_EQ(reply.body["checks"][check]["state"], "ok") << check << ": " << reply.raw;
  }
}

// Real parts where one is missing: both cameras play the test video, the Maestro's port does
// not exist. The head is degraded (it sees, it cannot move), with the port named.
TEST(Health, AMaestroThatIsNotThereIsDegradedNamingIt) {
  Config config = apiTestConfig();
  config.cameras.left = config.cameras.right = std::string(VERGENCE_SOURCE_DIR) + "/tests/data/Megamind.avi";
  config.cameras.fps = 5;
  config.servos.device = "/dev/vergence-no-such-maestro";
  auto app = startApp(config);
  ASSERT_TRUE(waitForStatus(app->port(), [](const json& s) { return s["frame"].get<std::uint64_t>() >= 10; }, 400));
  const JsonReply reply = healthOfACyclingLoop(app->port());
  ASSERT_EQ(reply.status, 200) << reply.raw;
  EXPECT_EQ(reply.body["state"], "degraded") << reply.raw;
  ASSERT_EQ(reply.body["reasons"].size(), 1u) << reply.raw;
  EXPECT_EQ(reply.body["reasons"][0].get<std::string>().rfind("servos (/dev/vergence-no-such-maestro): ", 0), 0u)
      << reply.raw;
  EXPECT_EQ(reply.body["checks"]["servos"]["state"], "degraded");
  EXPECT_EQ(reply.body["checks"]["cameras"]["state"], "ok");
  EXPECT_EQ(reply.body["checks"]["loop"]["state"], "ok");
}

// The count of 200s in a metrics text (0 when there is none yet).
double okCount(const std::string& metrics) {
  const std::string key = "vergence_http_requests_total{code=\"200\"} ";
  const auto at = metrics.find(key);
  return at == std::string::npos ? 0 : std::stod(metrics.substr(at + key.size()));
}

TEST_F(ServiceApi, MetricsArePrometheusText) {
  const double before = okCount(request(port(), "GET", "/metrics").raw);
  ASSERT_EQ(request(port(), "GET", "/api/status").status, 200);
  const JsonReply reply = request(port(), "GET", "/metrics");
  // Both answers before this one are counted by now: a request is counted before its answer is
  // written, not after it was sent (that was a race with the client's next request).
  EXPECT_EQ(okCount(reply.raw), before + 2) << reply.raw;
  ASSERT_EQ(reply.status, 200);
  EXPECT_EQ(reply.headers.find("Content-Type")->second.rfind("text/plain", 0), 0u);
  for (const char* name : {"vergence_loop_hz", "vergence_detect_seconds", "vergence_frames_dropped_total",
                           "vergence_stream_clients", "vergence_servo_commands_total", "vergence_jpeg_encodes_total",
                           "process_resident_memory_bytes", "vergence_heap_in_use_bytes", "vergence_heap_free_bytes"}) {
    EXPECT_NE(reply.raw.find(std::string("# TYPE ") + name + " "), std::string::npos) << name;
    EXPECT_NE(reply.raw.find(std::string("\n") + name + " "), std::string::npos) << name;
  }
  EXPECT_NE(reply.raw.find("vergence_http_requests_total{code=\"200\"}"), std::string::npos);
}

TEST_F(ServiceApi, UnknownRouteIs404Json) {
  const JsonReply reply = request(port(), "GET", "/api/nothing-here");
  EXPECT_EQ(reply.status, 404);
  EXPECT_EQ(reply.body["error"], "not found");
  EXPECT_NE(detailOf(reply).find("/api/nothing-here"), std::string::npos);
  EXPECT_EQ(request(port(), "GET", "/stream/middle.mjpg").status, 404);
  EXPECT_EQ(request(port(), "GET", "/snapshot/third.jpg").status, 404);
  EXPECT_EQ(request(port(), "GET", "/missing.js").status, 404);
}

// The first landing ended the whole server on this request: the 404's detail quoted a path that
// is not UTF-8 and the JSON serialiser threw in an HTTP worker.
TEST_F(ServiceApi, PathThatIsNotUtf8Is404JsonAndTheServerGoesOn) {
  for (const char* path : {"/%c0%ae", "/api/%ff%fe", "/stream/%80.mjpg", "/%ed%a0%80x"}) {
    const JsonReply reply = request(port(), "GET", path);
    EXPECT_EQ(reply.status, 404) << path;
    ASSERT_TRUE(reply.body.is_object()) << path << ": " << reply.raw;
    EXPECT_EQ(reply.body["error"], "not found") << path;
    // The detail is valid UTF-8 (it parsed), with the bad bytes replaced.
    EXPECT_NE(detailOf(reply).find("\xEF\xBF\xBD"), std::string::npos) << detailOf(reply);
  }
  EXPECT_EQ(request(port(), "GET", "/api/status").status, 200);
}

TEST_F(ServiceApi, WrongMethodIs405WithAllow) {
  JsonReply reply = request(port(), "DELETE", "/api/status");
  EXPECT_EQ(reply.status, 405);
  EXPECT_EQ(reply.headers.find("Allow")->second, "GET, HEAD");
  EXPECT_EQ(reply.body["error"], "method not allowed");
  reply = request(port(), "GET", "/api/jog");
  EXPECT_EQ(reply.status, 405);
  EXPECT_EQ(reply.headers.find("Allow")->second, "POST");
  reply = request(port(), "POST", "/api/config", json::object());
  EXPECT_EQ(reply.status, 405);
  EXPECT_EQ(reply.headers.find("Allow")->second, "GET, HEAD, PATCH");
  EXPECT_EQ(request(port(), "PUT", "/stream/left.mjpg", json::object()).status, 405);
}

TEST_F(ServiceApi, OversizedBodyIs413) {
  const std::string big = R"({"mode": ")" + std::string(100 * 1024, 'x') + R"("})";
  const JsonReply reply = request(port(), "PUT", "/api/mode", std::optional<std::string>(big));
  EXPECT_EQ(reply.status, 413);
  EXPECT_EQ(reply.body["error"], "body too large");
}

TEST_F(ServiceApi, SimShowsTheTruthAndPlacesTheTarget) {
  JsonReply reply = request(port(), "GET", "/api/sim");
  ASSERT_EQ(reply.status, 200) << reply.raw;
  EXPECT_NEAR(reply.body["target_mm"]["z"].get<double>(), 600, 1e-6);
  EXPECT_GT(reply.body["true_depth_mm"].get<double>(), 0);
  reply = request(port(), "PUT", "/api/sim/target", json{{"position_mm", {{"x", 50}, {"y", -20}, {"z", 900}}}});
  ASSERT_EQ(reply.status, 200) << reply.raw;
  reply = request(port(), "GET", "/api/sim");
  EXPECT_NEAR(reply.body["target_mm"]["x"].get<double>(), 50, 1e-6);
  EXPECT_NEAR(reply.body["target_mm"]["z"].get<double>(), 900, 1e-6);
  EXPECT_EQ(reply.body["motion"], "fixed");
  reply = request(port(), "PUT", "/api/sim/target", json{{"motion", "circle"}, {"width_mm", 200}});
  ASSERT_EQ(reply.status, 200) << reply.raw;
  EXPECT_EQ(reply.body["motion"], "circle");
  // The short form the issue gives: the point itself, in mm in the head frame.
  reply = request(port(), "PUT", "/api/sim/target", json{{"x", -30}, {"y", 10}, {"z", 750}});
  ASSERT_EQ(reply.status, 200) << reply.raw;
  EXPECT_EQ(reply.body["motion"], "fixed");
  EXPECT_NEAR(reply.body["target_mm"]["x"].get<double>(), -30, 1e-6);
  EXPECT_NEAR(reply.body["target_mm"]["z"].get<double>(), 750, 1e-6);
  ASSERT_EQ(request(port(), "PUT", "/api/sim/target", json{{"position_mm", {{"x", 0}, {"y", 0}, {"z", 600}}}}).status, 200);
}

TEST_F(ServiceApi, SimTargetShowsAChessboardWhereTheFaceWas) {
  ASSERT_EQ(request(port(), "PUT", "/api/sim/target", json{{"x", 20}, {"y", 0}, {"z", 500}}).status, 200);
  JsonReply reply = request(port(), "PUT", "/api/sim/target",
                            json{{"show", "chessboard"}, {"orientation_deg", {25, -10, 0}}});
  ASSERT_EQ(reply.status, 200) << reply.raw;
  EXPECT_EQ(reply.body["show"], "chessboard");
  EXPECT_EQ(reply.body["orientation_deg"][0], 25);
  EXPECT_NEAR(reply.body["target_mm"]["x"].get<double>(), 20, 1e-6);  // where the face was
  // A new place keeps what the board shows and its turn.
  reply = request(port(), "PUT", "/api/sim/target", json{{"x", 0}, {"y", 0}, {"z", 450}});
  ASSERT_EQ(reply.status, 200) << reply.raw;
  EXPECT_EQ(reply.body["show"], "chessboard");
  EXPECT_EQ(reply.body["orientation_deg"][1], -10);
  reply = request(port(), "PUT", "/api/sim/target", json{{"show", "hologram"}});
  EXPECT_EQ(reply.status, 400);
  EXPECT_NE(detailOf(reply).find("show"), std::string::npos) << detailOf(reply);
  reply = request(port(), "PUT", "/api/sim/target", json{{"orientation_deg", {0, 95, 0}}});
  EXPECT_EQ(reply.status, 400);
  EXPECT_NE(detailOf(reply).find("orientation_deg"), std::string::npos) << detailOf(reply);
  EXPECT_EQ(request(port(), "GET", "/api/sim").body["show"], "chessboard");  // refusals changed nothing
  reply = request(port(), "PUT", "/api/sim/target",
                  json{{"show", "face"}, {"orientation_deg", {0, 0, 0}}, {"x", 0}, {"y", 0}, {"z", 600}});
  ASSERT_EQ(reply.status, 200) << reply.raw;
  EXPECT_EQ(reply.body["show"], "face");
}

TEST_F(ServiceApi, SimRefusesBadTargets) {
  JsonReply reply = request(port(), "PUT", "/api/sim/target", json{{"position_mm", {{"x", 0}, {"y", 0}, {"z", -100}}}});
  EXPECT_EQ(reply.status, 400);
  EXPECT_NE(detailOf(reply).find("position_mm"), std::string::npos) << detailOf(reply);
  reply = request(port(), "PUT", "/api/sim/target", json{{"motion", "zigzag"}});
  EXPECT_EQ(reply.status, 400);
  EXPECT_NE(detailOf(reply).find("motion"), std::string::npos) << detailOf(reply);
  EXPECT_EQ(request(port(), "PUT", "/api/sim/target", json{{"position_mm", {{"x", 0}}}}).status, 400);
  reply = request(port(), "PUT", "/api/sim/target", json{{"x", 0}, {"z", 600}});
  EXPECT_EQ(reply.status, 400);
  EXPECT_NE(detailOf(reply).find("position_mm.y"), std::string::npos) << detailOf(reply);
  reply = request(port(), "PUT", "/api/sim/target", json{{"x", 0}, {"y", 0}, {"z", "near"}});
  EXPECT_EQ(reply.status, 400);
  EXPECT_EQ(request(port(), "PUT", "/api/sim/target", json{{"x", 0}, {"y", 0}, {"z", 600}, {"position_mm", {0, 0, 600}}}).status, 400);
}

TEST_F(ServiceApi, StreamClientsAboveTheCapGet503) {
  Config config = apiTestConfig();
  config.http.max_stream_clients = 2;
  auto capped = startApp(config);
  const int capped_port = capped->port();
  std::array<std::atomic<bool>, 2> connected{};
  std::atomic<bool> hang_up{false};
  std::vector<std::jthread> holders;
  for (std::size_t i = 0; i < connected.size(); ++i) {
    holders.emplace_back([&, i, capped_port] {
      httplib::Client client("127.0.0.1", capped_port);
      client.Get("/stream/left.mjpg", [&](const char*, std::size_t) {
        connected[i] = true;
        return !hang_up.load();
      });
    });
  }
  ASSERT_TRUE(waitForStatus(capped_port, [&](const json&) { return connected[0] && connected[1]; }));
  const JsonReply reply = request(capped_port, "GET", "/stream/right.mjpg");
  EXPECT_EQ(reply.status, 503);
  EXPECT_EQ(reply.body["error"], "too many stream clients");
  EXPECT_NE(request(capped_port, "GET", "/metrics").raw.find("vergence_stream_clients 2"), std::string::npos);
  hang_up = true;
  holders.clear();
  EXPECT_TRUE(waitForStatus(capped_port, [&](const json&) {
    return request(capped_port, "GET", "/metrics").raw.find("vergence_stream_clients 0") != std::string::npos;
  }));
}

TEST(HardwareRig, SimIs404WhenTheRigIsNotSimulated) {
  const Config config = apiTestConfig();
  auto app = startApp(config, std::make_unique<HardwareLookingRig>(config));
  JsonReply reply = request(app->port(), "GET", "/api/sim");
  EXPECT_EQ(reply.status, 404);
  EXPECT_EQ(reply.body["error"], "not simulated");
  EXPECT_EQ(request(app->port(), "PUT", "/api/sim/target", json{{"position_mm", {{"x", 0}, {"y", 0}, {"z", 500}}}}).status, 404);
}

TEST(UnpluggedCameras, SnapshotsStreamsAndHealthSayTheSourceIsDown) {
  const Config config = apiTestConfig();
  app::Application app(config, std::make_unique<UnpluggedRig>(config));
  app.start();
  JsonReply reply = request(app.port(), "GET", "/snapshot/left.jpg");
  EXPECT_EQ(reply.status, 503);
  EXPECT_EQ(reply.body["error"], "source down");
  EXPECT_EQ(request(app.port(), "GET", "/stream/stereo.mjpg").status, 503);
  reply = request(app.port(), "GET", "/api/health");
  EXPECT_EQ(reply.status, 503);
  EXPECT_EQ(reply.body["state"], "down");
  EXPECT_NE(reply.body["reasons"].dump().find("unplugged"), std::string::npos) << reply.raw;
}

}  // namespace
}  // namespace vergence::testing

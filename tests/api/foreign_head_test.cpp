// A head the server knows only through its ports, as the real one: a simulated head with the
// errors of real hardware (seed-like neutral, scale and lens errors, a deadband, servos slower
// than the configuration says, a camera latency nobody told the server) serves its Maestro on
// a pseudo-terminal and its cameras as MJPEG over HTTP. A second server, configured with the
// nominal values only, drives it through its termios driver and its MJPEG reader, calibrates
// it from known distances and measures depth. The truth stays in the head's process; the test
// reads it there.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <utility>

#include "api/api_fixture.hpp"

using namespace vergence;
using namespace vergence::testing;

namespace {

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("vergence-foreign-" + name + "-" + std::to_string(::getpid())))
      .string();
}

struct Reading {
  double depth_mm = 0;
  double true_mm = 0;
};

// The server's depth once it has converged on the target at `z_mm` (placed on the head), and the
// head's true depth for its physical pose at that moment.
std::optional<Reading> converge(int head_port, int server_port, double z_mm) {
  const JsonReply placed = request(head_port, "PUT", "/api/sim/target",
                                   nlohmann::json{{"position_mm", {{"x", 0}, {"y", 0}, {"z", z_mm}}},
                                                  {"motion", "fixed"}});
  if (placed.status != 200) return std::nullopt;
  // Converged on the new place: the eyes' vergence must have followed (a converged flag from
  // before the move does not count), and stays so for a few status polls.
  int calm = 0;
  std::uint64_t last_frame = 0;
  for (int i = 0; i < 600 && calm < 5; ++i) {
    const JsonReply s = request(server_port, "GET", "/api/status");
    const bool on = s.status == 200 && s.body["converged"].is_boolean() &&
                    s.body["converged"].get<bool>() && s.body["depth_mm"].is_number() &&
                    std::abs(s.body["depth_mm"].get<double>() - z_mm) < 0.4 * z_mm;
    const std::uint64_t frame = s.body.value("frame", 0ull);
    if (on && frame != last_frame) ++calm;
    if (!on) calm = 0;
    last_frame = frame;
    ::usleep(50000);
  }
  if (calm < 5) return std::nullopt;
  const JsonReply s = request(server_port, "GET", "/api/status");
  const JsonReply truth = request(head_port, "GET", "/api/sim");
  if (!s.body["depth_mm"].is_number()) return std::nullopt;
  return Reading{s.body["depth_mm"].get<double>(), truth.body["true_depth_mm"].get<double>()};
}

// A server that knows the head at `head_port` only through its pty Maestro and its streams,
// configured with the nominal values; its calibration file is `name` in the temp folder.
Config serverFor(const Config& head, int head_port, const std::string& name) {
  const std::string base = "http://127.0.0.1:" + std::to_string(head_port);
  Config config = apiTestConfig();
  config.servos.device = head.sim.maestro_pty;
  config.cameras.left = base + "/stream/left.mjpg";
  config.cameras.right = base + "/stream/right.mjpg";
  config.calibration.file = tempPath(name);
  std::filesystem::remove(config.calibration.file);
  return config;
}

// Starts a calibration procedure and waits (at most `max_s`) for its job to end: the job.
nlohmann::json runProcedure(int port, const std::string& name, double max_s) {
  const JsonReply started = request(port, "POST", "/api/calibration/procedures/" + name);
  if (started.status != 202) return started.body;
  nlohmann::json job;
  for (int i = 0; i < static_cast<int>(max_s / 0.05); ++i) {
    job = request(port, "GET", "/api/calibration").body["job"];
    if (job.value("state", "") != "running") break;
    ::usleep(50000);
  }
  return job;
}

}  // namespace

TEST(ForeignHead, ASecondServerCalibratesAHeadItKnowsOnlyThroughItsPorts) {
  Config head = apiTestConfig();
  head.control.mode = "manual";  // its own loop commands nothing
  head.sim.profile = "seed-like";
  head.sim.seed = 3;
  head.sim.latency_ms = 200;     // exposure to delivery, beyond what its stamps say
  head.sim.stamp_exposure = false;
  head.sim.maestro_pty = tempPath("maestro");
  for (Joint joint : kAllJoints) head.servos.joint(joint).servo_speed_deg_s = 200;
  auto head_app = startApp(head);
  ASSERT_TRUE(head_app);

  Config config = serverFor(head, head_app->port(), "calibration.json");
  config.control.mode = "geometric";
  auto server = startApp(config);
  ASSERT_TRUE(server);
  const int port = server->port();
  const JsonReply first = request(port, "GET", "/api/status");
  EXPECT_FALSE(first.body["cameras"]["simulated"].get<bool>()) << first.raw;

  const double test_mm = 700;
  const auto before = converge(head_app->port(), port, test_mm);
  ASSERT_TRUE(before) << request(port, "GET", "/api/status").raw;
  const double error_before = before->depth_mm - before->true_mm;

  for (double distance : {300.0, 500.0, 1000.0}) {
    ASSERT_EQ(request(head_app->port(), "PUT", "/api/sim/target",
                      nlohmann::json{{"position_mm", {{"x", 0}, {"y", 0}, {"z", distance}}},
                                     {"motion", "fixed"}})
                  .status,
              200);
    const JsonReply sample =
        request(port, "POST", "/api/calibration/samples", nlohmann::json{{"distance_mm", distance}});
    ASSERT_EQ(sample.status, 200) << distance << ": " << sample.raw << "\n" << request(port, "GET", "/api/status").raw;
  }
  const JsonReply solved = request(port, "POST", "/api/calibration/solve", nlohmann::json::object());
  ASSERT_EQ(solved.status, 200) << solved.raw;

  const auto after = converge(head_app->port(), port, test_mm);
  ASSERT_TRUE(after) << request(port, "GET", "/api/status").raw;
  const double error_after = after->depth_mm - after->true_mm;
  std::printf("foreign head at %.0f mm: uncalibrated %+.1f mm, calibrated %+.1f mm (true %.1f)\n",
              test_mm, error_before, error_after, after->true_mm);
  EXPECT_LT(std::abs(error_after), 0.02 * after->true_mm);
  EXPECT_LT(std::abs(error_after), 0.5 * std::abs(error_before));
  server.reset();
  std::filesystem::remove(config.calibration.file);
}

namespace {

// The faults the rotation procedure of a server miswired by `miswire` names, through the
// head's pty Maestro (where channel numbers are real) and its streams, as one text; empty (and
// a test failure) when the procedure did not end with a list of faults.
std::string rotationFaultWords(const std::function<void(Config&)>& miswire) {
  Config head = apiTestConfig();
  head.control.mode = "manual";
  head.sim.maestro_pty = tempPath("maestro-rotation");
  auto head_app = startApp(head);
  if (!head_app) {
    ADD_FAILURE() << "the head did not start";
    return "";
  }
  Config config = serverFor(head, head_app->port(), "calibration-rotation.json");
  miswire(config);
  config.control.mode = "manual";
  auto server = startApp(config);
  if (!server) {
    ADD_FAILURE() << "the server did not start";
    return "";
  }
  const nlohmann::json job = runProcedure(server->port(), "rotation", 60);
  server.reset();
  std::filesystem::remove(config.calibration.file);
  const nlohmann::json& faults = job.contains("result") ? job["result"]["faults"] : job;
  if (job.value("state", "") != "done" || !faults.is_array() || faults.empty()) {
    ADD_FAILURE() << "no faults named: " << job.dump();
    return "";
  }
  std::printf("faults: %s\n", faults.dump().c_str());
  return faults.dump();
}

}  // namespace

// The wiring faults of a first day, which only a real channel map can make: the eyes' servo
// plugs swapped, and the neck's. In-process the simulated rig maps joints itself, so these
// need the Maestro on its port.
TEST(ForeignHead, RotationNamesTheEyesChannelsSwapped) {
  const std::string words = rotationFaultWords([](Config& config) {
    std::swap(config.servos.joint(Joint::Left).channel, config.servos.joint(Joint::Right).channel);
  });
  ASSERT_FALSE(words.empty());
  EXPECT_NE(words.find("each other's channels"), std::string::npos) << words;
  EXPECT_NE(words.find("servos.joints.left.channel"), std::string::npos) << words;
  EXPECT_NE(words.find("servos.joints.right.channel"), std::string::npos) << words;
}

TEST(ForeignHead, RotationNamesPanAndTiltExchanged) {
  const std::string words = rotationFaultWords([](Config& config) {
    std::swap(config.servos.joint(Joint::Pan).channel, config.servos.joint(Joint::Tilt).channel);
  });
  ASSERT_FALSE(words.empty());
  EXPECT_NE(words.find("pan and tilt are on each other's channels"), std::string::npos) << words;
  EXPECT_NE(words.find("servos.joints.pan.channel"), std::string::npos) << words;
  EXPECT_NE(words.find("servos.joints.tilt.channel"), std::string::npos) << words;
}

TEST(ForeignHead, RotationTellsSwappedCamerasFromSwappedChannels) {
  // Crossed images again, but now the channels are right and the streams exchanged: the two
  // parallel views say which (the room shows further left in the right camera's image).
  const std::string words = rotationFaultWords([](Config& config) {
    std::swap(config.cameras.left, config.cameras.right);
  });
  ASSERT_FALSE(words.empty());
  EXPECT_NE(words.find("the cameras are swapped"), std::string::npos) << words;
  EXPECT_EQ(words.find("servos.joints.left.channel"), std::string::npos) << words;
}

TEST(ForeignHead, TimingMeasuresALatencyNobodyToldTheServerAndTheLoopStillConverges) {
  // 200 ms from exposure to delivery on the head, arrival stamps: what the server sees of it
  // is that plus the stream's encoding and transfer, which the timing step measures too.
  Config head = apiTestConfig();
  head.control.mode = "manual";
  head.sim.latency_ms = 200;
  head.sim.stamp_exposure = false;
  head.sim.maestro_pty = tempPath("maestro-timing");
  auto head_app = startApp(head);
  ASSERT_TRUE(head_app);

  Config config = serverFor(head, head_app->port(), "calibration-timing.json");
  config.control.mode = "geometric";
  auto server = startApp(config);
  ASSERT_TRUE(server);
  const int port = server->port();
  const nlohmann::json job = runProcedure(port, "timing", 90);
  ASSERT_EQ(job.value("state", ""), "done") << job.dump();
  std::printf("timing over the ports: %s\n", job["result"].dump().c_str());
  const double period_ms = 1000.0 / config.cameras.fps;
  // The status is the loop's last published one: wait for one published after the job.
  const std::uint64_t done_at = request(port, "GET", "/api/status").body.value("frame", 0ull);
  nlohmann::json status;
  for (int i = 0; i < 200; ++i) {
    status = request(port, "GET", "/api/status").body;
    if (status.value("frame", 0ull) > done_at + 2) break;
    ::usleep(50000);
  }
  for (const char* eye : {"left", "right"}) {
    const nlohmann::json& r = job["result"][eye];
    ASSERT_TRUE(r["applied_ms"].is_number()) << r.dump();
    // Never below the head's own 200 ms; the stream adds its part, at most a frame or two.
    EXPECT_GE(r["applied_ms"].get<double>(), 200.0 - period_ms) << eye;
    EXPECT_LE(r["applied_ms"].get<double>(), 200.0 + 3 * period_ms) << eye;
    EXPECT_EQ(status["cameras"][eye]["latency_origin"], "measured") << status["cameras"].dump();
    EXPECT_NEAR(status["cameras"][eye]["latency_ms"].get<double>(), r["applied_ms"].get<double>(), 1e-6);
  }
  // With the latency known the loop fixates as before, and the reading is sane.
  const auto reading = converge(head_app->port(), port, 600);
  ASSERT_TRUE(reading) << request(port, "GET", "/api/status").raw;
  EXPECT_NEAR(reading->depth_mm, reading->true_mm, 0.05 * reading->true_mm);
  server.reset();
  std::filesystem::remove(config.calibration.file);
}

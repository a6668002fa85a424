// Real cameras as IP cameras: a second server reads the first one's MJPEG streams part by part
// (the contract's http:// source), with simulated servos as a dry run.
#include <gtest/gtest.h>

#include "api/api_fixture.hpp"

using namespace vergence;
using namespace vergence::testing;

TEST(IpCameraSource, AServerWatchesAnotherServersStreamsAsItsCameras) {
  const Config source_config = apiTestConfig();
  auto source = startApp(source_config);
  ASSERT_TRUE(source);

  Config config = apiTestConfig();
  const std::string base = "http://127.0.0.1:" + std::to_string(source->port());
  config.cameras.left = base + "/stream/left.mjpg";
  config.cameras.right = base + "/stream/right.mjpg";
  config.control.mode = "manual";
  auto viewer = startApp(config);
  ASSERT_TRUE(viewer);

  // Frames come through the network source and the viewer finds the simulated face in them.
  const bool seen = waitForStatus(viewer->port(), [](const nlohmann::json& s) {
    return s["frame"].get<int>() > 3 && s["cameras"]["left"]["ok"].get<bool>() &&
           s["cameras"]["right"]["ok"].get<bool>() && !s["faces"]["left"].is_null() &&
           !s["faces"]["right"].is_null();
  }, 400);
  const JsonReply status = request(viewer->port(), "GET", "/api/status");
  ASSERT_TRUE(seen) << status.raw;
  EXPECT_EQ(status.body["cameras"]["left"]["source"], config.cameras.left);
  EXPECT_FALSE(status.body["cameras"]["simulated"].get<bool>());
  // The first server stamps its parts with their exposure; the viewer uses the stamps.
  for (const char* eye : {"left", "right"}) {
    EXPECT_EQ(status.body["cameras"][eye]["timestamp_source"], "part_header") << eye;
    EXPECT_EQ(status.body["cameras"][eye]["timestamp_detail"].get<std::string>().rfind("X-Timestamp on ", 0), 0u)
        << status.body["cameras"][eye]["timestamp_detail"];
  }
  // Real cameras with simulated servos: the commands go nowhere, and the status says so.
  EXPECT_TRUE(status.body["servo_controller"]["dry_run"].get<bool>());
  // The viewer has no simulation to offer.
  EXPECT_EQ(request(viewer->port(), "GET", "/api/sim").status, 404);
}

TEST(IpCameraSource, AnUnreachableUrlIsReportedAndTheServerStaysUp) {
  Config config = apiTestConfig();
  // A port nothing listens on (the first server's, after it is gone).
  int dead_port = 0;
  {
    auto gone = startApp(apiTestConfig());
    ASSERT_TRUE(gone);
    dead_port = gone->port();
  }
  config.cameras.left = "http://127.0.0.1:" + std::to_string(dead_port) + "/stream/left.mjpg";
  config.cameras.right = "http://127.0.0.1:" + std::to_string(dead_port) + "/stream/right.mjpg";
  config.control.mode = "manual";
  auto app = std::make_unique<app::Application>(config);
  const int port = app->start();
  const bool reported = waitForStatus(port, [&](const nlohmann::json& s) {
    const std::string error = s["cameras"]["left"]["error"].get<std::string>();
    return error.find(config.cameras.left) != std::string::npos && !s["cameras"]["left"]["ok"].get<bool>();
  }, 200);
  EXPECT_TRUE(reported) << request(port, "GET", "/api/status").raw;
  const JsonReply health = request(port, "GET", "/api/health");
  EXPECT_NE(health.body.dump().find("down"), std::string::npos) << health.raw;
  EXPECT_EQ(request(port, "GET", "/snapshot/left.jpg").status, 503);
  app->stop();
}

// MQTT against a real mosquitto broker on loopback: the status, availability and discovery a
// subscriber sees, commands from the broker moving the head, bad payloads ignored, the
// control rule, the snapshot as bytes when viewing is protected (and the token never sent),
// and a broker restart survived.
#include <gtest/gtest.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <thread>

#include "api/api_fixture.hpp"
#include "api/mqtt_test_support.hpp"

namespace vergence::testing {
namespace {

using nlohmann::json;

json parsed(const ReceivedMessage& m) {
  return json::parse(m.payload, nullptr, false);
}

class MqttApi : public ::testing::Test {
 protected:
  void startServer(const std::function<void(Config&)>& adjust = {}) {
    Config config = apiTestConfig();
    MqttConfig mqtt;
    mqtt.port = broker_.port();
    mqtt.prefix = "test/head";
    mqtt.rate_hz = 5;
    mqtt.reconnect_max_s = 2;
    config.mqtt = mqtt;
    if (adjust) adjust(config);
    app_ = startApp(config);
    ASSERT_TRUE(eventually([&] { return app_->mqtt()->status().connected; }))
        << app_->mqtt()->status().last_error;
  }
  std::string url(const std::string& path = "") const {
    return "http://127.0.0.1:" + std::to_string(app_->port()) + path;
  }
  json status() const { return request(app_->port(), "GET", "/api/status").body; }

  MosquittoBroker broker_;
  std::unique_ptr<app::Application> app_;
};

TEST_F(MqttApi, StatusCarriesDepthAnglesAndHealthAndAvailabilityIsRetained) {
  startServer();
  TestMqttClient client(broker_.port(), {"test/head/#"});
  const auto fixated = client.waitFor("test/head/status", [](const ReceivedMessage& m) {
    const json s = parsed(m);
    return s.is_object() && s["depth_mm"].is_number() && s["converged"] == true;
  });
  ASSERT_TRUE(fixated) << "no converged status on test/head/status";
  const json s = parsed(*fixated);
  EXPECT_EQ(s["mode"], "geometric");
  EXPECT_NEAR(s["depth_mm"].get<double>(), 600, 30);
  EXPECT_TRUE(s["depth_sigma_mm"].is_number());
  EXPECT_NEAR(s["fixation_mm"]["z"].get<double>(), 600, 30);
  for (const char* joint : {"pan", "tilt", "left", "right"})
    EXPECT_TRUE(s["servos"][joint]["angle_deg"].is_number());
  // The cameras and servos are fine; the loop is too unless this machine is too loaded for the
  // real-time simulated cameras (under half their rate: degraded, and it says so). Under a
  // load average of 10-18 that happened while other suites ran beside this one.
  EXPECT_EQ(s["health"]["checks"]["cameras"]["state"], "ok");
  EXPECT_EQ(s["health"]["checks"]["servos"]["state"], "ok");
  const json& loop_check = s["health"]["checks"]["loop"];
  if (loop_check["state"] != "ok") {
    EXPECT_EQ(loop_check["state"], "degraded") << loop_check.dump();
    ASSERT_EQ(loop_check["reasons"].size(), 1u) << loop_check.dump();
    EXPECT_NE(loop_check["reasons"][0].get<std::string>().find("under half the cameras'"), std::string::npos)
        << loop_check.dump();
  }
  EXPECT_EQ(s["health"]["state"], loop_check["state"]);

  // A subscriber that comes later finds the head's availability kept by the broker.
  const auto online = client.waitFor(
      "test/head/availability", [](const ReceivedMessage& m) { return m.payload == "online"; });
  ASSERT_TRUE(online);
  EXPECT_TRUE(online->retained);
  // Published at the rate as well as on change: more statuses keep coming while nothing changes.
  const std::size_t before = client.count("test/head/status");
  EXPECT_TRUE(client.waitFor(
      "test/head/status", [](const ReceivedMessage&) { return true; }, std::chrono::seconds(20),
      before + 3));
}

TEST_F(MqttApi, DiscoveryDescribesTheHeadForHomeAssistant) {
  startServer();
  TestMqttClient client(broker_.port(), {"homeassistant/#", "test/head/snapshot_url"});
  const std::string base = "homeassistant/sensor/test_head/depth/config";
  const auto depth = client.waitFor(base, [](const ReceivedMessage& m) { return m.retained; });
  ASSERT_TRUE(depth) << "no retained depth sensor config";
  const json d = parsed(*depth);
  EXPECT_EQ(d["state_topic"], "test/head/status");
  EXPECT_EQ(d["unit_of_measurement"], "mm");
  EXPECT_EQ(d["device"]["configuration_url"], url("/"));
  EXPECT_EQ(d["availability_topic"], "test/head/availability");

  const auto select = client.waitFor("homeassistant/select/test_head/mode/config",
                                     [](const ReceivedMessage& m) { return !m.payload.empty(); });
  ASSERT_TRUE(select);
  EXPECT_EQ(parsed(*select)["options"], json(loop::ControlLoop::modes()));
  const auto button = client.waitFor("homeassistant/button/test_head/recenter/config",
                                     [](const ReceivedMessage& m) { return !m.payload.empty(); });
  ASSERT_TRUE(button);
  EXPECT_EQ(parsed(*button)["payload_press"], "PRESS");
  const auto image = client.waitFor("homeassistant/image/test_head/left_eye/config",
                                    [](const ReceivedMessage&) { return true; });
  ASSERT_TRUE(image);
  EXPECT_EQ(parsed(*image)["url_topic"], "test/head/snapshot_url");

  // The image entity's URL is the snapshot, and the server answers it with a JPEG.
  const auto snapshot =
      client.waitFor("test/head/snapshot_url", [](const ReceivedMessage&) { return true; });
  ASSERT_TRUE(snapshot);
  EXPECT_EQ(snapshot->payload, url("/snapshot/left.jpg"));
  httplib::Client http("127.0.0.1", app_->port());
  const auto jpeg = http.Get("/snapshot/left.jpg");
  ASSERT_TRUE(jpeg);
  EXPECT_EQ(jpeg->status, 200);
  EXPECT_FALSE(decodeJpeg(jpeg->body).empty());
}

TEST_F(MqttApi, CommandsFromTheBrokerMoveTheHead) {
  startServer();
  TestMqttClient client(broker_.port(), {});
  client.publish("test/head/set/mode", "manual");
  ASSERT_TRUE(waitForStatus(app_->port(), [](const json& s) { return s["mode"] == "manual"; }));

  ASSERT_EQ(
      request(app_->port(), "POST", "/api/jog", json{{"joint", "pan"}, {"delta_deg", 10}}).status,
      200);
  ASSERT_TRUE(waitForStatus(app_->port(),
                            [](const json& s) { return s["servos"]["pan"]["angle_deg"] > 9; }));
  client.publish("test/head/recenter", "PRESS");  // Home Assistant's button
  ASSERT_TRUE(waitForStatus(
      app_->port(), [](const json& s) { return s["servos"]["pan"]["position_qus"] == 5984; }));

  client.publish("test/head/look", R"({"point_mm": {"x": 200, "y": 0, "z": 800}})");
  EXPECT_TRUE(waitForStatus(app_->port(),
                            [](const json& s) { return s["servos"]["pan"]["angle_deg"] > 2; }));
  EXPECT_EQ(app_->mqtt()->status().commands, 3u);  // mode, recenter, look (the jog was HTTP)
  EXPECT_EQ(app_->mqtt()->status().ignored, 0u);
}

TEST_F(MqttApi, BadPayloadsAreIgnoredWithAReason) {
  startServer();
  TestMqttClient client(broker_.port(), {});
  const auto ignoredBecomes = [&](std::uint64_t n) {
    return eventually([&] { return app_->mqtt()->status().ignored == n; });
  };
  client.publish("test/head/set/mode", "sideways");
  ASSERT_TRUE(ignoredBecomes(1));
  std::string modes;
  for (const auto& m : loop::ControlLoop::modes()) modes += (modes.empty() ? "" : ", ") + m;
  EXPECT_EQ(app_->mqtt()->status().last_ignored,
            "test/head/set/mode: \"sideways\" is not one of " + modes);
  client.publish("test/head/look", "{\"point_mm\": ");
  ASSERT_TRUE(ignoredBecomes(2));
  EXPECT_NE(app_->mqtt()->status().last_ignored.find("is not valid JSON"), std::string::npos);
  // Valid JSON, but the loop refuses a look in an automatic mode (HTTP would answer 409).
  client.publish("test/head/look", R"({"point_mm": {"x": 0, "y": 0, "z": 500}})");
  ASSERT_TRUE(ignoredBecomes(3));
  EXPECT_NE(app_->mqtt()->status().last_ignored.find("test/head/look: refused"), std::string::npos)
      << app_->mqtt()->status().last_ignored;
  client.publish("test/head/look", std::string(70000, ' '));
  ASSERT_TRUE(ignoredBecomes(4));
  EXPECT_EQ(app_->mqtt()->status().last_ignored,
            "test/head/look: 70000 bytes, more than a command may have (65536)");
  // Still listening: a good command after the bad ones works.
  EXPECT_EQ(status()["mode"], "geometric");
  client.publish("test/head/set/mode", "gradual");
  EXPECT_TRUE(waitForStatus(app_->port(), [](const json& s) { return s["mode"] == "gradual"; }));
}

TEST_F(MqttApi, ARetainedCommandIsNotReplayed) {
  {
    TestMqttClient early(broker_.port(), {});
    early.publish("test/head/set/mode", "manual", /*retain=*/true);
  }
  TestMqttClient observer(broker_.port(), {"test/head/set/mode"});
  ASSERT_TRUE(
      observer.waitFor("test/head/set/mode", [](const ReceivedMessage& m) { return m.retained; }));
  startServer();
  ASSERT_TRUE(eventually([&] { return app_->mqtt()->status().ignored == 1; }));
  EXPECT_NE(app_->mqtt()->status().last_ignored.find("a retained command"), std::string::npos);
  EXPECT_EQ(status()["mode"], "geometric");
}

TEST_F(MqttApi, WithControlOffTheHeadTakesNoCommands) {
  // Subscribed before the head connects, so that it sees the removals as they are sent (an
  // empty retained message deletes the broker's copy and is not kept for later subscribers).
  TestMqttClient client(broker_.port(), {"test/head/status", "homeassistant/#"});
  startServer([](Config& c) { c.mqtt->control = false; });
  EXPECT_FALSE(app_->mqtt()->status().control);
  // No command entities for Home Assistant: their configs are removed (empty, retained).
  const auto select = client.waitFor("homeassistant/select/test_head/mode/config",
                                     [](const ReceivedMessage&) { return true; });
  ASSERT_TRUE(select);
  EXPECT_EQ(select->payload, "");
  ASSERT_TRUE(client.waitFor("homeassistant/sensor/test_head/depth/config",
                             [](const ReceivedMessage& m) { return !m.payload.empty(); }));

  client.publish("test/head/set/mode", "manual");
  client.publish("test/head/recenter", "PRESS");
  // Three more publications at 5 Hz after the commands went out, and the mode has not moved.
  const std::size_t after = client.count("test/head/status");
  ASSERT_TRUE(client.waitFor(
      "test/head/status", [](const ReceivedMessage&) { return true; }, std::chrono::seconds(20),
      after + 3));
  EXPECT_EQ(status()["mode"], "geometric");
  EXPECT_EQ(app_->mqtt()->status().commands, 0u);
  EXPECT_EQ(app_->mqtt()->status().ignored, 0u);  // not even received: nothing was subscribed
}

// CONTRACT.md: MQTT control is on by default only when no HTTP token is set; with one it needs
// "control": true in mqtt. (The loop is read directly: HTTP would want the token.)
TEST_F(MqttApi, AnHttpTokenTurnsControlOffUnlessMqttAsksForIt) {
  const std::string token(48, 'a');
  startServer([&](Config& c) { c.http.token = token; });
  EXPECT_FALSE(app_->mqtt()->status().control);
  app_.reset();

  startServer([&](Config& c) {
    c.http.token = token;
    c.mqtt->control = true;
  });
  EXPECT_TRUE(app_->mqtt()->status().control);
  TestMqttClient client(broker_.port(), {});
  client.publish("test/head/set/mode", "manual");
  EXPECT_TRUE(eventually([&] { return app_->loop().status().mode == "manual"; }));
  EXPECT_EQ(app_->mqtt()->status().commands, 1u);
}

// Behind http.protect_viewing the snapshot URL answers 401 without the token, and a URL with
// ?token= in a retained message would hand the secret to every subscriber: the image entity
// reads the JPEG from a topic instead, and no payload or topic ever carries the token.
TEST_F(MqttApi, WithProtectedViewingTheSnapshotComesAsBytesAndTheTokenNeverLeaves) {
  const std::string token = "mqtt-must-never-see-this-7f3a9c2e51d04b86";
  // A URL retained by an earlier run without protection, which would now only answer 401.
  TestMqttClient watcher(broker_.port(), {"#"});
  {
    TestMqttClient earlier(broker_.port(), {});
    earlier.publish("test/head/snapshot_url", "http://127.0.0.1:1/snapshot/left.jpg", true);
    ASSERT_TRUE(watcher.waitFor("test/head/snapshot_url",
                                [](const ReceivedMessage& m) { return !m.payload.empty(); }));
  }
  startServer([&](Config& c) {
    c.http.token = token;
    c.http.protect_viewing = true;
  });

  const auto image = watcher.waitFor("homeassistant/image/test_head/left_eye/config",
                                     [](const ReceivedMessage& m) { return !m.payload.empty(); });
  ASSERT_TRUE(image);
  EXPECT_EQ(parsed(*image)["image_topic"], "test/head/snapshot");
  EXPECT_EQ(parsed(*image)["content_type"], "image/jpeg");
  EXPECT_FALSE(parsed(*image).contains("url_topic"));
  EXPECT_TRUE(watcher.waitFor("test/head/snapshot_url",
                              [](const ReceivedMessage& m) { return m.payload.empty(); }))
      << "the stale retained URL is not removed";

  // The bytes are the left eye's picture, at most once a second although status goes at 5 Hz.
  const std::size_t before = watcher.count("test/head/snapshot");
  const auto first = watcher.waitFor(
      "test/head/snapshot", [](const ReceivedMessage&) { return true; }, std::chrono::seconds(20),
      before);
  ASSERT_TRUE(first) << "no JPEG on test/head/snapshot";
  EXPECT_FALSE(first->retained);
  const cv::Mat picture = decodeJpeg(first->payload);
  EXPECT_EQ(picture.size(), cv::Size(320, 240));
  const std::size_t at_first = watcher.count("test/head/snapshot");
  std::this_thread::sleep_for(std::chrono::milliseconds(3500));
  const std::size_t in_window = watcher.count("test/head/snapshot") - at_first;
  EXPECT_GE(in_window, 2u) << "the picture should keep coming";
  EXPECT_LE(in_window, 4u) << "more than one picture a second";
  EXPECT_GE(app_->mqtt()->status().snapshots, 3u);

  // The URL really would not have worked without the token.
  httplib::Client http("127.0.0.1", app_->port());
  const auto refused = http.Get("/snapshot/left.jpg");
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 401);

  // Nothing published in all that time carries the token, whatever the topic.
  const std::vector<ReceivedMessage> seen = watcher.all();
  EXPECT_GT(seen.size(), 20u);
  for (const ReceivedMessage& m : seen) {
    EXPECT_EQ(m.payload.find(token), std::string::npos) << "the token is in " << m.topic;
    EXPECT_EQ(m.topic.find(token), std::string::npos);
  }
  // A subscriber that comes later finds no snapshot URL kept by the broker.
  TestMqttClient later(broker_.port(), {"test/head/snapshot_url", "test/head/availability"});
  ASSERT_TRUE(later.waitFor("test/head/availability",
                            [](const ReceivedMessage& m) { return m.retained; }));
  EXPECT_EQ(later.count("test/head/snapshot_url"), 0u);
}

TEST_F(MqttApi, ReconnectsWhenTheBrokerRestarts) {
  startServer();
  EXPECT_EQ(app_->mqtt()->status().connects, 1u);
  broker_.stop();
  ASSERT_TRUE(eventually([&] { return !app_->mqtt()->status().connected; }));
  EXPECT_FALSE(app_->mqtt()->status().last_error.empty());
  EXPECT_EQ(request(app_->port(), "GET", "/api/status").status,
            200);  // the head goes on regardless

  broker_.start();  // the same port, an empty broker: nothing retained survives
  ASSERT_TRUE(
      eventually([&] { return app_->mqtt()->status().connected; }, std::chrono::seconds(30)))
      << app_->mqtt()->status().last_error;
  EXPECT_EQ(app_->mqtt()->status().connects, 2u);
  TestMqttClient client(broker_.port(), {"test/head/#"});
  const auto online = client.waitFor(
      "test/head/availability", [](const ReceivedMessage& m) { return m.payload == "online"; });
  ASSERT_TRUE(online) << "availability not announced again after the reconnect";
  EXPECT_TRUE(online->retained);
  ASSERT_TRUE(client.waitFor("test/head/status",
                             [](const ReceivedMessage& m) { return parsed(m).is_object(); }));
  client.publish("test/head/set/mode", "manual");
  EXPECT_TRUE(waitForStatus(app_->port(), [](const json& s) { return s["mode"] == "manual"; }));
}

TEST_F(MqttApi, AStopSaysOffline) {
  startServer();
  TestMqttClient client(broker_.port(), {"test/head/availability"});
  ASSERT_TRUE(client.waitFor("test/head/availability",
                             [](const ReceivedMessage& m) { return m.payload == "online"; }));
  const std::size_t before = client.count("test/head/availability");
  app_->stop();
  const auto offline = client.waitFor(
      "test/head/availability", [](const ReceivedMessage& m) { return m.payload == "offline"; },
      std::chrono::seconds(20), before);
  ASSERT_TRUE(offline);
  // And the broker keeps it for the next subscriber.
  TestMqttClient later(broker_.port(), {"test/head/availability"});
  const auto kept =
      later.waitFor("test/head/availability", [](const ReceivedMessage& m) { return m.retained; });
  ASSERT_TRUE(kept);
  EXPECT_EQ(kept->payload, "offline");
}

}  // namespace
}  // namespace vergence::testing

// MQTT without a broker: the topics, the Home Assistant discovery documents, the command
// payloads, the control rule, the snapshot's URL or bytes, and the "publish now" rule.
#include "vergence/mqtt/mqtt_topics.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "vergence/mqtt/mqtt_bridge.hpp"
#include "vergence/mqtt/mqtt_commands.hpp"
#include "vergence/mqtt/status_change.hpp"

namespace vergence::mqtt {
namespace {

using nlohmann::json;

const std::vector<std::string> kModes{"gradual", "geometric", "manual"};

DiscoveryInfo info(bool control) {
  return {"lab/head-1", "homeassistant", "Vergence head", "0.1.0", "http://head.local:8080",
          kModes,       control};
}

json configOf(const std::vector<MqttMessage>& messages, const std::string& topic) {
  for (const auto& m : messages) {
    if (m.topic == topic) return m.payload.empty() ? json("") : json::parse(m.payload);
  }
  return nullptr;
}

TEST(MqttTopics, AllUnderThePrefix) {
  const MqttTopics t("lab/head-1");
  EXPECT_EQ(t.status, "lab/head-1/status");
  EXPECT_EQ(t.availability, "lab/head-1/availability");
  EXPECT_EQ(t.set_mode, "lab/head-1/set/mode");
  EXPECT_EQ(t.recenter, "lab/head-1/recenter");
  EXPECT_EQ(t.look, "lab/head-1/look");
  EXPECT_EQ(t.snapshot_url, "lab/head-1/snapshot_url");
  EXPECT_EQ(t.snapshot, "lab/head-1/snapshot");
  EXPECT_EQ(nodeId("lab/head-1"), "lab_head_1");
}

TEST(MqttDiscovery, TheHeadIsOneDeviceWithItsEntities) {
  const auto messages = discoveryMessages(info(true));
  const json depth = configOf(messages, "homeassistant/sensor/lab_head_1/depth/config");
  ASSERT_TRUE(depth.is_object());
  EXPECT_EQ(depth["state_topic"], "lab/head-1/status");
  EXPECT_EQ(depth["value_template"], "{{ value_json.depth_mm }}");
  EXPECT_EQ(depth["unit_of_measurement"], "mm");
  EXPECT_EQ(depth["device_class"], "distance");
  EXPECT_EQ(depth["availability_topic"], "lab/head-1/availability");
  EXPECT_EQ(depth["device"]["configuration_url"], "http://head.local:8080/");
  EXPECT_EQ(depth["device"]["identifiers"], json::array({"vergence_lab_head_1"}));

  const json mode = configOf(messages, "homeassistant/select/lab_head_1/mode/config");
  EXPECT_EQ(mode["command_topic"], "lab/head-1/set/mode");
  EXPECT_EQ(mode["options"], json(kModes));
  EXPECT_EQ(mode["value_template"], "{{ value_json.mode }}");
  const json button = configOf(messages, "homeassistant/button/lab_head_1/recenter/config");
  EXPECT_EQ(button["command_topic"], "lab/head-1/recenter");
  EXPECT_EQ(button["payload_press"], "PRESS");
  const json image = configOf(messages, "homeassistant/image/lab_head_1/left_eye/config");
  EXPECT_EQ(image["url_topic"], "lab/head-1/snapshot_url");
  EXPECT_FALSE(image.contains("image_topic"));

  // Every entity: its own unique id, the same device, retained.
  std::set<std::string> ids;
  for (const auto& m : messages) {
    EXPECT_TRUE(m.retain) << m.topic;
    const json doc = json::parse(m.payload);
    ids.insert(doc["unique_id"].get<std::string>());
    EXPECT_EQ(doc["device"], depth["device"]) << m.topic;
  }
  EXPECT_EQ(ids.size(), messages.size());
  EXPECT_EQ(messages.size(), 7u);
}

TEST(MqttDiscovery, WithoutControlTheCommandEntitiesAreRemoved) {
  const auto messages = discoveryMessages(info(false));
  EXPECT_EQ(configOf(messages, "homeassistant/select/lab_head_1/mode/config"), json(""));
  EXPECT_EQ(configOf(messages, "homeassistant/button/lab_head_1/recenter/config"), json(""));
  EXPECT_TRUE(configOf(messages, "homeassistant/sensor/lab_head_1/depth/config").is_object());
}

// Viewing behind the token: Home Assistant gets the JPEG on a topic instead of a URL it
// could not open.
TEST(MqttDiscovery, WithProtectedViewingTheImageComesAsBytes) {
  DiscoveryInfo protected_info = info(true);
  protected_info.snapshot_bytes = true;
  const auto messages = discoveryMessages(protected_info);
  const json image = configOf(messages, "homeassistant/image/lab_head_1/left_eye/config");
  ASSERT_TRUE(image.is_object());
  EXPECT_EQ(image["image_topic"], "lab/head-1/snapshot");
  EXPECT_EQ(image["content_type"], "image/jpeg");
  EXPECT_FALSE(image.contains("url_topic"));
  EXPECT_EQ(image["unique_id"], "lab_head_1_left_eye") << "the same entity either way";
}

TEST(MqttDiscovery, TheSnapshotNeedsATokenOnlyWhenViewingIsProtected) {
  HttpConfig http;
  EXPECT_FALSE(snapshotNeedsToken(http));
  http.token = "a-token";
  EXPECT_FALSE(snapshotNeedsToken(http)) << "a token alone protects changes, not viewing";
  http.protect_viewing = true;
  EXPECT_TRUE(snapshotNeedsToken(http));
  http.token.clear();
  EXPECT_FALSE(snapshotNeedsToken(http)) << "no token, nothing to ask for";
}

TEST(MqttCommands, PayloadsBecomeCommandsOrAReason) {
  const MqttTopics t("vergence");
  const auto parse = [&](const std::string& topic, const std::string& payload,
                         bool retained = false) {
    return parseCommand(t, kModes, topic, payload, retained);
  };
  ASSERT_TRUE(std::holds_alternative<SetModeCommand>(parse("vergence/set/mode", "manual\n")));
  EXPECT_EQ(std::get<SetModeCommand>(parse("vergence/set/mode", " manual\n")).mode, "manual");
  EXPECT_TRUE(std::holds_alternative<RecenterCommand>(parse("vergence/recenter", "PRESS")));
  EXPECT_TRUE(std::holds_alternative<RecenterCommand>(parse("vergence/recenter", "")));
  const auto look = parse("vergence/look", R"({"point_mm": {"x": 10, "y": -5, "z": 700}})");
  ASSERT_TRUE(std::holds_alternative<LookCommand>(look));
  EXPECT_EQ(*std::get<LookCommand>(look).request.point_mm, cv::Vec3d(10, -5, 700));

  const auto reason = [&](const MqttCommand& c) {
    return std::holds_alternative<IgnoredMessage>(c) ? std::get<IgnoredMessage>(c).reason
                                                     : "(a command)";
  };
  EXPECT_EQ(reason(parse("vergence/set/mode", "sideways")),
            "vergence/set/mode: \"sideways\" is not one of gradual, geometric, manual");
  EXPECT_EQ(reason(parse("vergence/set/mode", std::string("\xff\x01", 2))),
            "vergence/set/mode: \"??\" is not one of gradual, geometric, manual");
  EXPECT_EQ(reason(parse("vergence/look", "{not json")),
            "vergence/look: \"{not json\" is not valid JSON");
  EXPECT_EQ(reason(parse("vergence/look", R"({"point_mm": {"x": 0, "z": 5}})")),
            "vergence/look: point_mm.y must be a finite number");
  EXPECT_EQ(reason(parse("vergence/look", "[1, 2]")),
            "vergence/look: the body must be a JSON object");
  EXPECT_EQ(reason(parse("vergence/recenter", "PRESS", true)),
            "vergence/recenter: a retained command (it would repeat at every reconnect)");
  EXPECT_EQ(reason(parse("vergence/status", "{}")), "vergence/status: not a command topic");
  EXPECT_EQ(reason(parse("vergence/recenter", std::string(65537, 'x'))),
            "vergence/recenter: 65537 bytes, more than a command may have (65536)");
}

TEST(MqttCommands, ControlFollowsTheContractsRule) {
  MqttConfig m;
  EXPECT_TRUE(mqttControlEnabled(m, /*http_token_set=*/false));
  EXPECT_FALSE(mqttControlEnabled(m, true));
  m.control = true;
  EXPECT_TRUE(mqttControlEnabled(m, true));
  m.control = false;
  EXPECT_FALSE(mqttControlEnabled(m, false));
}

TEST(MqttCommands, DefaultPublicUrl) {
  EXPECT_EQ(defaultPublicUrl("127.0.0.1", 8080, "box"), "http://127.0.0.1:8080");
  EXPECT_EQ(defaultPublicUrl("0.0.0.0", 8080, "box"), "http://box:8080");
  EXPECT_EQ(defaultPublicUrl("::", 8080, ""), "http://127.0.0.1:8080");
  EXPECT_EQ(defaultPublicUrl("::1", 9000, "box"), "http://[::1]:9000");
}

TEST(MqttStatusChange, WhatIsPublishedAtOnce) {
  const json base = {{"mode", "geometric"},
                     {"converged", false},
                     {"target", "tracking"},
                     {"depth_mm", 600.2},
                     {"faces", {{"left", {{"x", 1}}}, {"right", nullptr}}},
                     {"health", {{"state", "ok"}}},
                     {"frame", 10}};
  EXPECT_TRUE(notableChange(nullptr, base));
  json next = base;
  next["frame"] = 11;
  next["depth_mm"] = 600.9;
  EXPECT_FALSE(notableChange(base, next));
  for (const auto& [pointer, value] :
       std::vector<std::pair<std::string, json>>{{"/mode", "manual"},
                                                 {"/converged", true},
                                                 {"/target", "lost"},
                                                 {"/depth_mm", nullptr},
                                                 {"/faces/right", {{"x", 2}}},
                                                 {"/health/state", "degraded"}}) {
    json changed = base;
    changed[json::json_pointer(pointer)] = value;
    EXPECT_TRUE(notableChange(base, changed)) << pointer;
  }
}

}  // namespace
}  // namespace vergence::mqtt

// The "mqtt" section: off when absent, the contract's keys, refusals naming the key, the
// password read from its file and never echoed.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "vergence/config/config_loader.hpp"

using namespace vergence;
using nlohmann::json;

namespace {

std::string refusal(const json& document) {
  try {
    configFromJson(document);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(accepted)";
}

std::string writeFile(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("vergence-mqtt-config-" + name);
  std::ofstream(path) << text;
  return path.string();
}

}  // namespace

TEST(MqttConfig, OffWhenAbsentAndTheContractsExampleLoads) {
  EXPECT_FALSE(configFromJson(json::object()).mqtt.has_value());
  EXPECT_FALSE(configToJson(configFromJson(json::object())).contains("mqtt"));
  const Config c = configFromJson(
      json::parse(R"({"mqtt": {"host": "127.0.0.1", "port": 1883, "prefix": "vergence"}})"));
  ASSERT_TRUE(c.mqtt.has_value());
  EXPECT_EQ(c.mqtt->host, "127.0.0.1");
  EXPECT_EQ(c.mqtt->port, 1883);
  EXPECT_EQ(c.mqtt->prefix, "vergence");
  EXPECT_FALSE(c.mqtt->control.has_value());  // the rule decides: on unless an HTTP token is set
  EXPECT_TRUE(c.mqtt->discovery);
  EXPECT_DOUBLE_EQ(c.mqtt->rate_hz, 1.0);
}

TEST(MqttConfig, RefusalsNameTheKey) {
  EXPECT_EQ(refusal(json::parse(R"({"mqtt": {"port": 0}})")), "mqtt.port: 0 is outside 1..65535");
  EXPECT_EQ(refusal(json::parse(R"({"mqtt": {"prefix": "head/#"}})")),
            "mqtt.prefix: \"head/#\" contains an MQTT wildcard (+ or #)");
  EXPECT_EQ(refusal(json::parse(R"({"mqtt": {"prefix": "head/"}})")),
            "mqtt.prefix: \"head/\" has an empty topic level (a leading, trailing or double /)");
  EXPECT_EQ(refusal(json::parse(R"({"mqtt": {"prefix": ""}})")), "mqtt.prefix: must not be empty");
  EXPECT_EQ(refusal(json::parse(R"({"mqtt": {"rate_hz": 0}})")),
            "mqtt.rate_hz: 0 is outside 0.01..30");
  EXPECT_EQ(refusal(json::parse(R"({"mqtt": {"control": "yes"}})")),
            "mqtt.control: \"yes\" is not true, false or null");
  EXPECT_EQ(refusal(json::parse(R"({"mqtt": {"public_url": "head.local:8080"}})")),
            "mqtt.public_url: \"head.local:8080\" is not an http:// or https:// URL");
  EXPECT_EQ(refusal(json::parse(R"({"mqtt": {"passwd": "x"}})")), "mqtt.passwd: unknown key");
  EXPECT_EQ(refusal(json::parse(R"({"mqtt": {"password_file": "/nonexistent/mqtt"}})")),
            "mqtt.password_file: needs mqtt.username");
  EXPECT_EQ(refusal(json::parse(
                R"({"mqtt": {"username": "head", "password_file": "/nonexistent/mqtt"}})")),
            "mqtt.password_file: /nonexistent/mqtt cannot be read");
  const std::string empty = writeFile("empty", "\nsecond line\n");
  EXPECT_EQ(refusal({{"mqtt", {{"username", "head"}, {"password_file", empty}}}}),
            "mqtt.password_file: " + empty + " has an empty first line");
}

TEST(MqttConfig, ThePasswordComesFromItsFileAndIsNeverEchoed) {
  const std::string file = writeFile("password", "s3cret-Passw0rd\r\nignored\n");
  const json document = {
      {"mqtt", {{"username", "head"}, {"password_file", file}, {"control", true}}}};
  const Config c = configFromJson(document);
  EXPECT_EQ(c.mqtt->password, "s3cret-Passw0rd");
  const json echoed = configToJson(c);
  EXPECT_EQ(echoed["mqtt"]["password_file"], file);
  EXPECT_EQ(echoed["mqtt"]["control"], true);
  EXPECT_FALSE(echoed["mqtt"].contains("password"));
  EXPECT_EQ(echoed.dump().find("s3cret"), std::string::npos);
}

TEST(MqttConfig, TheEchoLoadsBackTheSame) {
  // PATCH /api/config merges into the echo and loads it again: an unset control (null) too.
  const Config c = configFromJson(json::parse(
      R"({"mqtt": {"prefix": "lab/head-1", "public_url": "http://head.local:8080/"}})"));
  const json echoed = configToJson(c);
  EXPECT_TRUE(echoed["mqtt"]["control"].is_null());
  EXPECT_EQ(echoed["mqtt"]["public_url"], "http://head.local:8080");
  EXPECT_EQ(configToJson(configFromJson(echoed)), echoed);
}

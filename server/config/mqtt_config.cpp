// Reads and echoes the "mqtt" section (see mqtt_config.hpp); the password file is read here so
// that a missing or empty one refuses the start naming mqtt.password_file.
#include "mqtt_config.hpp"

#include <fstream>

namespace vergence::config_detail {
namespace {

// MQTT topic levels: no wildcards, no empty level, nothing the broker would refuse.
void checkTopicPrefix(const JsonReader& r, const std::string& key, const std::string& prefix) {
  if (prefix.find_first_of("+#") != std::string::npos)
    r.fail(key, "\"" + prefix + "\" contains an MQTT wildcard (+ or #)");
  if (prefix.front() == '/' || prefix.back() == '/' || prefix.find("//") != std::string::npos) {
    r.fail(key, "\"" + prefix + "\" has an empty topic level (a leading, trailing or double /)");
  }
  if (prefix.find('\0') != std::string::npos) r.fail(key, "contains a NUL character");
}

std::string readPassword(const JsonReader& r, const std::string& path) {
  std::ifstream in(path);
  if (!in) r.fail("password_file", path + " cannot be read");
  std::string line;
  std::getline(in, line);
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line.empty()) r.fail("password_file", path + " has an empty first line");
  return line;
}

}  // namespace

MqttConfig readMqtt(JsonReader r) {
  MqttConfig m;
  r.string("host", m.host);
  r.integer("port", m.port, 1, 65535);
  r.string("prefix", m.prefix);
  checkTopicPrefix(r, "prefix", m.prefix);
  r.string("client_id", m.client_id, true);
  r.string("username", m.username, true);
  r.string("password_file", m.password_file, true);
  if (!m.password_file.empty()) {
    if (m.username.empty()) r.fail("password_file", "needs mqtt.username");
    m.password = readPassword(r, m.password_file);
  }
  r.number("rate_hz", m.rate_hz, 0.01, 30);
  r.optionalBoolean("control", m.control);
  r.boolean("discovery", m.discovery);
  r.string("discovery_prefix", m.discovery_prefix);
  checkTopicPrefix(r, "discovery_prefix", m.discovery_prefix);
  r.string("public_url", m.public_url, true);
  if (!m.public_url.empty() && m.public_url.rfind("http://", 0) != 0 &&
      m.public_url.rfind("https://", 0) != 0) {
    r.fail("public_url", "\"" + m.public_url + "\" is not an http:// or https:// URL");
  }
  while (!m.public_url.empty() && m.public_url.back() == '/') m.public_url.pop_back();
  r.string("device_name", m.device_name);
  r.integer("keepalive_s", m.keepalive_s, 5, 3600);
  r.integer("reconnect_max_s", m.reconnect_max_s, 1, 3600);
  r.finish();
  return m;
}

nlohmann::json mqttToJson(const MqttConfig& m) {
  nlohmann::json out = {{"host", m.host},
                        {"port", m.port},
                        {"prefix", m.prefix},
                        {"client_id", m.client_id},
                        {"username", m.username},
                        {"password_file", m.password_file},
                        {"rate_hz", m.rate_hz},
                        {"discovery", m.discovery},
                        {"discovery_prefix", m.discovery_prefix},
                        {"public_url", m.public_url},
                        {"device_name", m.device_name},
                        {"keepalive_s", m.keepalive_s},
                        {"reconnect_max_s", m.reconnect_max_s}};
  // Unset means "on unless an HTTP token is set"; echoed as null so the rule stays visible.
  out["control"] = m.control ? nlohmann::json(*m.control) : nlohmann::json(nullptr);
  return out;
}

}  // namespace vergence::config_detail

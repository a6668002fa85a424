// Topic names and Home Assistant MQTT discovery documents (see mqtt_topics.hpp).
#include "vergence/mqtt/mqtt_topics.hpp"

#include <cctype>

namespace vergence::mqtt {
namespace {

using nlohmann::json;

std::string text(const json& document) {
  return document.dump(-1, ' ', false, json::error_handler_t::replace);
}

}  // namespace

MqttTopics::MqttTopics(const std::string& prefix)
    : status(prefix + "/status"),
      availability(prefix + "/availability"),
      snapshot_url(prefix + "/snapshot_url"),
      snapshot(prefix + "/snapshot"),
      set_mode(prefix + "/set/mode"),
      recenter(prefix + "/recenter"),
      look(prefix + "/look") {}

std::string nodeId(const std::string& prefix) {
  std::string id;
  for (const unsigned char c : prefix)
    id += std::isalnum(c) ? static_cast<char>(std::tolower(c)) : '_';
  return id;
}

std::vector<MqttMessage> discoveryMessages(const DiscoveryInfo& info) {
  const MqttTopics topics(info.prefix);
  const std::string node = nodeId(info.prefix);
  const json device = {
      {"identifiers", {"vergence_" + node}}, {"name", info.device_name},
      {"manufacturer", "vergence"},          {"model", "active stereo camera head"},
      {"sw_version", info.version},          {"configuration_url", info.public_url + "/"}};
  const auto entity = [&](const std::string& object, const std::string& name) {
    return json{{"name", name},
                {"unique_id", node + "_" + object},
                {"availability_topic", topics.availability},
                {"payload_available", "online"},
                {"payload_not_available", "offline"},
                {"device", device}};
  };
  const auto configTopic = [&](const std::string& component, const std::string& object) {
    return info.discovery_prefix + "/" + component + "/" + node + "/" + object + "/config";
  };

  std::vector<MqttMessage> messages;
  json depth = entity("depth", "Depth");
  // A null depth (no fixation yet) renders "None", which Home Assistant takes as unknown.
  depth.update(
      {{"state_topic", topics.status},
       {"value_template", "{{ value_json.depth_mm }}"},
       {"unit_of_measurement", "mm"},
       {"device_class", "distance"},
       {"state_class", "measurement"},
       {"suggested_display_precision", 0},
       {"json_attributes_topic", topics.status},
       {"json_attributes_template",
        "{{ {'error_bar_mm': value_json.depth_sigma_mm, 'fixation_mm': value_json.fixation_mm, "
        "'converged': value_json.converged, 'mode': value_json.mode} | tojson }}"}});
  messages.push_back({configTopic("sensor", "depth"), text(depth)});

  json error_bar = entity("depth_error", "Depth error bar");
  error_bar.update({{"state_topic", topics.status},
                    {"value_template", "{{ value_json.depth_sigma_mm }}"},
                    {"unit_of_measurement", "mm"},
                    {"device_class", "distance"},
                    {"state_class", "measurement"},
                    {"suggested_display_precision", 1},
                    {"entity_category", "diagnostic"}});
  messages.push_back({configTopic("sensor", "depth_error"), text(error_bar)});

  json converged = entity("converged", "Converged");
  converged.update({{"state_topic", topics.status},
                    {"value_template", "{{ 'ON' if value_json.converged else 'OFF' }}"}});
  messages.push_back({configTopic("binary_sensor", "converged"), text(converged)});

  json health = entity("health", "Health");
  health.update({{"state_topic", topics.status},
                 {"value_template", "{{ value_json.health.state }}"},
                 {"device_class", "enum"},
                 {"options", {"ok", "degraded", "down"}},
                 {"entity_category", "diagnostic"}});
  messages.push_back({configTopic("sensor", "health"), text(health)});

  json image = entity("left_eye", "Left eye");
  if (info.snapshot_bytes)
    image.update({{"image_topic", topics.snapshot}, {"content_type", "image/jpeg"}});
  else
    image.update({{"url_topic", topics.snapshot_url}});
  messages.push_back({configTopic("image", "left_eye"), text(image)});

  if (info.control) {
    json mode = entity("mode", "Mode");
    mode.update({{"command_topic", topics.set_mode},
                 {"state_topic", topics.status},
                 {"value_template", "{{ value_json.mode }}"},
                 {"options", info.modes}});
    messages.push_back({configTopic("select", "mode"), text(mode)});
    json recenter = entity("recenter", "Recenter");
    recenter.update({{"command_topic", topics.recenter}, {"payload_press", "PRESS"}});
    messages.push_back({configTopic("button", "recenter"), text(recenter)});
  } else {
    messages.push_back({configTopic("select", "mode"), ""});
    messages.push_back({configTopic("button", "recenter"), ""});
  }
  return messages;
}

}  // namespace vergence::mqtt

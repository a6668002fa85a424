// The topics of one head under its prefix, and the Home Assistant discovery documents that
// describe them: pure, so that both are tested without a broker.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace vergence::mqtt {

struct MqttTopics {
  explicit MqttTopics(const std::string& prefix);
  std::string status;        // the /api/status JSON with "health"
  std::string availability;  // "online" / "offline", retained; "offline" is the last will
  std::string snapshot_url;  // the left eye's snapshot URL, retained (the image entity reads it)
  std::string snapshot;      // the left eye's snapshot JPEG itself, when the URL needs a token
  std::string set_mode;      // payload: a mode's name
  std::string recenter;      // any payload (Home Assistant's button sends "PRESS")
  std::string look;          // payload: POST /api/look's JSON body
};

// What a discovery document needs to know about the head.
struct DiscoveryInfo {
  std::string prefix;            // the head's topic prefix
  std::string discovery_prefix;  // Home Assistant's, "homeassistant"
  std::string device_name;
  std::string version;
  std::string public_url;  // the dashboard, without a trailing /
  std::vector<std::string> modes;
  bool control = true;  // false: no mode select, no recenter button
  // The image entity reads the JPEG bytes on `snapshot` (image_topic) rather than a URL on
  // `snapshot_url`: viewing needs the token, and a URL that works would have to carry it.
  bool snapshot_bytes = false;
};

struct MqttMessage {
  std::string topic;
  std::string payload;  // empty with retain: removes a retained document (and the entity)
  bool retain = true;
};

// "vergence/head-1" -> "vergence_head_1": the node id and the base of every unique_id.
std::string nodeId(const std::string& prefix);
// One retained config per entity: depth and depth error bar sensors, converged binary sensor,
// health sensor, left-eye image (by URL or by its bytes), and with control the mode select and the recenter button
// (without control, empty payloads that remove them).
std::vector<MqttMessage> discoveryMessages(const DiscoveryInfo& info);

}  // namespace vergence::mqtt

// The head on an MQTT broker: its status on <prefix>/status at mqtt.rate_hz and on every
// notable change, retained availability with a last will, Home Assistant discovery, the left
// snapshot (its URL, or when viewing needs the token its JPEG at most once a second), and the
// command topics (when control over MQTT is allowed). One thread of its own does all the
// network work, reconnecting with a doubling pause; the control loop is only read (status
// snapshots) and given queued commands, never waited on.
//
// Threads: start()/stop()/status() from any thread; everything else runs on the bridge's.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <stop_token>
#include <string>
#include <thread>

#include "vergence/api/services.hpp"
#include "vergence/config/config.hpp"

namespace vergence::mqtt {

struct MqttBridgeOptions {
  std::string public_url;  // the dashboard, for discovery (snapshot URL, configuration_url)
  bool control = true;     // subscribe to the command topics (mqttControlEnabled)
  std::string version;     // the device's sw_version
  // Publish the left snapshot's JPEG on <prefix>/snapshot instead of its URL: the URL would
  // need the token (http.protect_viewing), which must never go to the broker.
  bool snapshot_bytes = false;
};

// Snapshot JPEGs are published at the status rate but never more often than this: a frame is
// 30-60 kB, and Home Assistant's image entity is a picture, not a stream.
constexpr double kMostSnapshotsPerSecond = 1.0;

// Whether the snapshot URL needs a token, so MQTT must carry the JPEG itself.
bool snapshotNeedsToken(const HttpConfig& http);

struct MqttBridgeStatus {
  bool connected = false;
  bool control = false;
  std::uint64_t connects = 0;      // accepted connections (the first, then each reconnect)
  std::uint64_t publications = 0;  // status documents sent
  std::uint64_t snapshots = 0;     // snapshot JPEGs sent (snapshot_bytes only)
  std::uint64_t commands = 0;      // command messages applied
  std::uint64_t ignored = 0;       // messages refused (bad payload, retained, refused by the loop)
  std::string last_error;          // why the connection last failed or was lost
  std::string last_ignored;        // the last refused message's topic and reason
};

class MqttBridge {
 public:
  MqttBridge(const MqttConfig& config, MqttBridgeOptions options, api::Services& services);
  ~MqttBridge();
  MqttBridge(const MqttBridge&) = delete;
  MqttBridge& operator=(const MqttBridge&) = delete;

  void start();
  // Publishes "offline" (waiting at most a second for the broker's acknowledgement),
  // disconnects and joins the thread. Idempotent.
  void stop();
  MqttBridgeStatus status() const;

 private:
  class Session;
  void run(std::stop_token stop);

  MqttConfig config_;
  MqttBridgeOptions options_;
  api::Services& services_;
  mutable std::mutex mutex_;
  std::condition_variable_any wake_;
  MqttBridgeStatus status_;
  std::jthread thread_;
};

}  // namespace vergence::mqtt

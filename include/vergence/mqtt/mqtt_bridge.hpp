// The head on an MQTT broker: its status on <prefix>/status at mqtt.rate_hz and on every
// notable change, retained availability with a last will, Home Assistant discovery, and the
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
};

struct MqttBridgeStatus {
  bool connected = false;
  bool control = false;
  std::uint64_t connects = 0;      // accepted connections (the first, then each reconnect)
  std::uint64_t publications = 0;  // status documents sent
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

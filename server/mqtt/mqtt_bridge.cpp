// The bridge's thread: connect, loop, publish, reconnect (see mqtt_bridge.hpp).
#include "vergence/mqtt/mqtt_bridge.hpp"

#include <algorithm>
#include <chrono>

#include "vergence/api/http_json.hpp"
#include "vergence/api/status_documents.hpp"
#include "vergence/log/log.hpp"
#include "vergence/mqtt/mqtt_client.hpp"
#include "vergence/mqtt/mqtt_commands.hpp"
#include "vergence/mqtt/mqtt_topics.hpp"
#include "vergence/mqtt/status_change.hpp"

namespace vergence::mqtt {
namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

constexpr int kLoopTimeoutMs = 100;  // the longest the thread waits on the socket
constexpr auto kConnectTimeout = std::chrono::seconds(10);
constexpr auto kOfflineAckTimeout = std::chrono::seconds(1);

}  // namespace

bool snapshotNeedsToken(const HttpConfig& http) {
  // As the access guard decides for a viewing route (api/access_guard.cpp).
  return http.protect_viewing && !http.token.empty();
}

// One connection's worth of state, living on the bridge's thread only.
class MqttBridge::Session {
 public:
  Session(MqttBridge& bridge)
      : bridge_(bridge),
        config_(bridge.config_),
        topics_(config_.prefix),
        modes_(loop::ControlLoop::modes()),
        client_(clientOptions(), callbacks()) {}

  void run(std::stop_token stop) {
    auto pause = std::chrono::seconds(1);
    Clock::time_point next_attempt = Clock::now();
    while (!stop.stop_requested()) {
      if (!socket_open_) {
        if (!waitUntil(stop, next_attempt)) break;
        std::string error;
        if (client_.connect(error)) {
          socket_open_ = true;
          connect_started_ = Clock::now();
        } else {
          lost("cannot connect to " + config_.host + ":" + std::to_string(config_.port) + ": " +
               error);
          next_attempt = Clock::now() + pause;
          pause = std::min(pause * 2, std::chrono::seconds(config_.reconnect_max_s));
        }
        continue;
      }
      std::string error;
      const bool alive = client_.loop(kLoopTimeoutMs, error);
      if (connected_) pause = std::chrono::seconds(1);
      if (alive && !connected_ && Clock::now() - connect_started_ > kConnectTimeout) {
        client_.disconnect();
        error =
            "no answer from the broker within " + std::to_string(kConnectTimeout.count()) + " s";
      } else if (alive) {
        if (connected_) {
          publishStatusIfDue();
          publishSnapshotIfDue();
        }
        continue;
      }
      socket_open_ = false;
      setConnected(false);
      // After a refused login the broker hangs up: that is the refusal again, already logged.
      if (!refused_)
        lost("connection to " + config_.host + ":" + std::to_string(config_.port) +
             " lost: " + error);
      next_attempt = Clock::now() + pause;
      pause = std::min(pause * 2, std::chrono::seconds(config_.reconnect_max_s));
    }
    goOffline();
  }

 private:
  MqttClientOptions clientOptions() const {
    return {config_.host,     config_.port,        config_.client_id,    config_.username,
            config_.password, config_.keepalive_s, topics_.availability, "offline"};
  }

  MqttClientCallbacks callbacks() {
    MqttClientCallbacks c;
    c.connected = [this](int code) { onConnected(code); };
    c.disconnected = [this](int) { setConnected(false); };
    c.message = [this](const std::string& topic, const std::string& payload, bool retained) {
      onMessage(topic, payload, retained);
    };
    c.published = [this](int id) {
      if (id == offline_id_) offline_acked_ = true;
    };
    return c;
  }

  // Sleeps until `when` or a stop; false on a stop.
  bool waitUntil(const std::stop_token& stop, Clock::time_point when) {
    std::unique_lock lock(bridge_.mutex_);
    return !bridge_.wake_.wait_until(lock, stop, when, [] { return false; }) &&
           !stop.stop_requested();
  }

  void onConnected(int code) {
    refused_ = code != 0;
    if (refused_) {
      lost("the broker refused the connection: " + MqttClient::connackText(code));
      return;
    }
    {
      std::lock_guard lock(bridge_.mutex_);
      ++bridge_.status_.connects;
    }
    setConnected(true);
    log::info("mqtt", "connected to " + config_.host + ":" + std::to_string(config_.port) + " as " +
                          config_.prefix +
                          (bridge_.options_.control ? " (control on)" : " (control off)"));
    reported_error_.clear();
    if (bridge_.options_.control) {
      for (const std::string* topic : {&topics_.set_mode, &topics_.recenter, &topics_.look})
        client_.subscribe(*topic, 1);
    }
    if (config_.discovery) client_.subscribe(haStatusTopic(), 1);
    announce();
    last_status_ = nullptr;
    publishStatusIfDue();
  }

  // Availability, the snapshot URL and the discovery documents, all retained.
  void announce() {
    client_.publish(topics_.availability, "online", 1, true);
    // With the JPEG published instead, an empty retained message removes a URL an earlier run
    // may have left: without the token it would only answer 401.
    const bool bytes = bridge_.options_.snapshot_bytes;
    client_.publish(topics_.snapshot_url,
                    bytes ? "" : bridge_.options_.public_url + "/snapshot/left.jpg", 1, true);
    if (!config_.discovery) return;
    DiscoveryInfo info{config_.prefix,           config_.discovery_prefix,    config_.device_name,
                       bridge_.options_.version, bridge_.options_.public_url, modes_,
                       bridge_.options_.control, bytes};
    for (const MqttMessage& m : discoveryMessages(info))
      client_.publish(m.topic, m.payload, 1, m.retain);
  }

  std::string haStatusTopic() const { return config_.discovery_prefix + "/status"; }

  void onMessage(const std::string& topic, const std::string& payload, bool retained) {
    if (topic == haStatusTopic()) {
      if (payload == "online") announce();  // Home Assistant restarted: it forgot the entities
      return;
    }
    const MqttCommand command = parseCommand(topics_, modes_, topic, payload, retained);
    const loop::CommandResult result = applyCommand(bridge_.services_.loop, command);
    if (result.isOk()) {
      std::lock_guard lock(bridge_.mutex_);
      ++bridge_.status_.commands;
      return;
    }
    const std::string reason = std::holds_alternative<IgnoredMessage>(command)
                                   ? std::get<IgnoredMessage>(command).reason
                                   : topic + ": refused: " + result.error +
                                         (result.detail.empty() ? "" : " (" + result.detail + ")");
    {
      std::lock_guard lock(bridge_.mutex_);
      ++bridge_.status_.ignored;
      bridge_.status_.last_ignored = reason;
    }
    log::warn("mqtt", "ignored " + reason);
  }

  void publishStatusIfDue() {
    json document = api::statusJson(bridge_.services_);
    document["health"] = api::healthReport(bridge_.services_).body;
    const auto now = Clock::now();
    const auto period = std::chrono::duration<double>(1.0 / config_.rate_hz);
    if (!notableChange(last_status_, document) && now - last_published_ < period) return;
    if (!client_.publish(topics_.status, api::jsonText(document), 0, true)) return;
    last_status_ = std::move(document);
    last_published_ = now;
    std::lock_guard lock(bridge_.mutex_);
    ++bridge_.status_.publications;
  }

  // The left snapshot as /snapshot/left.jpg serves it (the same options, so the same encoded
  // bytes), for a new frame only, at most kMostSnapshotsPerSecond. Not retained: a picture
  // is only worth showing while the head is online, and the broker keeps no copy of the room.
  void publishSnapshotIfDue() {
    if (!bridge_.options_.snapshot_bytes) return;
    const auto now = Clock::now();
    const double rate = std::min(config_.rate_hz, kMostSnapshotsPerSecond);
    if (now - last_snapshot_ < std::chrono::duration<double>(1.0 / rate)) return;
    const auto frame = bridge_.services_.hub.latest();
    if (!frame || frame->sequence() == last_snapshot_sequence_) return;
    const hub::SharedJpeg jpeg = frame->jpeg(hub::StreamOptions{});
    if (!jpeg) return;
    const std::string payload(jpeg->begin(), jpeg->end());
    if (!client_.publish(topics_.snapshot, payload, 0, false)) return;
    last_snapshot_ = now;
    last_snapshot_sequence_ = frame->sequence();
    std::lock_guard lock(bridge_.mutex_);
    ++bridge_.status_.snapshots;
  }

  // "offline" by hand (a clean stop sends no last will), acknowledged or a second passed.
  void goOffline() {
    if (connected_ && client_.publish(topics_.availability, "offline", 1, true, &offline_id_)) {
      const auto deadline = Clock::now() + kOfflineAckTimeout;
      std::string error;
      while (!offline_acked_ && Clock::now() < deadline && client_.loop(kLoopTimeoutMs, error)) {
      }
    }
    if (socket_open_) {
      client_.disconnect();
      std::string error;
      client_.loop(kLoopTimeoutMs, error);
    }
    setConnected(false);
  }

  void setConnected(bool connected) {
    connected_ = connected;
    std::lock_guard lock(bridge_.mutex_);
    bridge_.status_.connected = connected;
  }

  // The same failure again and again (a broker that is down) is logged once.
  void lost(const std::string& error) {
    {
      std::lock_guard lock(bridge_.mutex_);
      bridge_.status_.last_error = error;
    }
    if (error == reported_error_) return;
    reported_error_ = error;
    log::warn("mqtt", error + "; retrying with a pause of up to " +
                          std::to_string(config_.reconnect_max_s) + " s");
  }

  MqttBridge& bridge_;
  const MqttConfig& config_;
  const MqttTopics topics_;
  const std::vector<std::string> modes_;
  MqttClient client_;
  bool socket_open_ = false;
  bool connected_ = false;
  bool refused_ = false;  // the last CONNACK said no
  Clock::time_point connect_started_{};
  json last_status_;
  Clock::time_point last_published_{};
  Clock::time_point last_snapshot_{};
  std::uint64_t last_snapshot_sequence_ = 0;
  std::string reported_error_;
  int offline_id_ = -1;
  bool offline_acked_ = false;
};

MqttBridge::MqttBridge(const MqttConfig& config, MqttBridgeOptions options, api::Services& services)
    : config_(config), options_(std::move(options)), services_(services) {
  status_.control = options_.control;
}

MqttBridge::~MqttBridge() {
  stop();
}

void MqttBridge::start() {
  if (thread_.joinable()) return;
  thread_ = std::jthread([this](std::stop_token stop) { run(stop); });
}

void MqttBridge::stop() {
  if (!thread_.joinable()) return;
  thread_.request_stop();
  wake_.notify_all();
  thread_.join();
}

MqttBridgeStatus MqttBridge::status() const {
  std::lock_guard lock(mutex_);
  return status_;
}

void MqttBridge::run(std::stop_token stop) {
  try {
    Session session(*this);
    session.run(stop);
  } catch (const std::exception& e) {
    // MQTT is telemetry beside the head: losing it must not end the server.
    log::error("mqtt", std::string("stopped: ") + e.what());
  } catch (...) {
    log::error("mqtt", "stopped: an unknown exception");
  }
}

}  // namespace vergence::mqtt

// libmosquitto behind a small C++ face: one broker connection, used from one thread only (the
// bridge's). Nothing here blocks for long: the connection is made without waiting (the TCP
// connect completes inside loop()), and loop() waits at most its timeout for the socket.
#pragma once

#include <functional>
#include <string>

struct mosquitto;
struct mosquitto_message;

namespace vergence::mqtt {

struct MqttClientOptions {
  std::string host;
  int port = 1883;
  std::string client_id;  // empty: the library makes one up (clean session)
  std::string username;   // empty: no login
  std::string password;
  int keepalive_s = 30;
  std::string will_topic;  // empty: no last will
  std::string will_payload;
};

struct MqttClientCallbacks {
  std::function<void(int connack_code)> connected;  // 0: accepted
  std::function<void(int reason)> disconnected;
  std::function<void(const std::string& topic, const std::string& payload, bool retained)> message;
  std::function<void(int message_id)> published;  // QoS 1: the broker's PUBACK
};

class MqttClient {
 public:
  MqttClient(const MqttClientOptions& options, MqttClientCallbacks callbacks);
  ~MqttClient();
  MqttClient(const MqttClient&) = delete;
  MqttClient& operator=(const MqttClient&) = delete;

  // Starts a connection (first or again); false with `error` set when it failed at once.
  bool connect(std::string& error);
  // Network work for up to `timeout_ms`: reads, writes, keepalive, callbacks. False when the
  // connection is gone (error says why); connect() again after a pause.
  bool loop(int timeout_ms, std::string& error);
  // Queued for sending; false when the library refused it (not connected, too big). `message_id`
  // identifies a QoS 1 publication in the `published` callback.
  bool publish(const std::string& topic, const std::string& payload, int qos, bool retain,
               int* message_id = nullptr);
  bool subscribe(const std::string& pattern, int qos);
  void disconnect();

  // A readable name for a CONNACK refusal code or a library error.
  static std::string connackText(int code);

 private:
  static void onConnect(mosquitto*, void* self, int code);
  static void onDisconnect(mosquitto*, void* self, int reason);
  static void onMessage(mosquitto*, void* self, const mosquitto_message* message);
  static void onPublish(mosquitto*, void* self, int message_id);

  MqttClientOptions options_;
  MqttClientCallbacks callbacks_;
  mosquitto* handle_ = nullptr;
  bool started_ = false;  // the first connect done; later ones are reconnects
};

}  // namespace vergence::mqtt

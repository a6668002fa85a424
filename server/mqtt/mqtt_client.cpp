// The libmosquitto wrapper (see mqtt_client.hpp).
#include "vergence/mqtt/mqtt_client.hpp"

#include <mosquitto.h>

#include <cerrno>
#include <cstring>
#include <mutex>
#include <stdexcept>

namespace vergence::mqtt {
namespace {

std::string errorText(int rc) {
  if (rc == MOSQ_ERR_ERRNO) return std::strerror(errno);
  return mosquitto_strerror(rc);
}

}  // namespace

MqttClient::MqttClient(const MqttClientOptions& options, MqttClientCallbacks callbacks)
    : options_(options), callbacks_(std::move(callbacks)) {
  static std::once_flag initialised;
  std::call_once(initialised, [] { mosquitto_lib_init(); });
  handle_ =
      mosquitto_new(options_.client_id.empty() ? nullptr : options_.client_id.c_str(), true, this);
  if (handle_ == nullptr)
    throw std::runtime_error(std::string("mqtt: mosquitto_new failed: ") + std::strerror(errno));
  mosquitto_int_option(handle_, MOSQ_OPT_PROTOCOL_VERSION, MQTT_PROTOCOL_V311);
  if (!options_.username.empty()) {
    mosquitto_username_pw_set(handle_, options_.username.c_str(),
                              options_.password.empty() ? nullptr : options_.password.c_str());
  }
  if (!options_.will_topic.empty()) {
    mosquitto_will_set(handle_, options_.will_topic.c_str(),
                       static_cast<int>(options_.will_payload.size()), options_.will_payload.data(),
                       1, true);
  }
  mosquitto_connect_callback_set(handle_, &MqttClient::onConnect);
  mosquitto_disconnect_callback_set(handle_, &MqttClient::onDisconnect);
  mosquitto_message_callback_set(handle_, &MqttClient::onMessage);
  mosquitto_publish_callback_set(handle_, &MqttClient::onPublish);
}

MqttClient::~MqttClient() {
  mosquitto_destroy(handle_);
}

bool MqttClient::connect(std::string& error) {
  const int rc = started_ ? mosquitto_reconnect_async(handle_)
                          : mosquitto_connect_async(handle_, options_.host.c_str(), options_.port,
                                                    options_.keepalive_s);
  started_ = true;
  if (rc == MOSQ_ERR_SUCCESS) return true;
  error = errorText(rc);
  return false;
}

bool MqttClient::loop(int timeout_ms, std::string& error) {
  const int rc = mosquitto_loop(handle_, timeout_ms, 1);
  if (rc == MOSQ_ERR_SUCCESS) return true;
  error = errorText(rc);
  return false;
}

bool MqttClient::publish(const std::string& topic, const std::string& payload, int qos, bool retain,
                         int* message_id) {
  return mosquitto_publish(handle_, message_id, topic.c_str(), static_cast<int>(payload.size()),
                           payload.data(), qos, retain) == MOSQ_ERR_SUCCESS;
}

bool MqttClient::subscribe(const std::string& pattern, int qos) {
  return mosquitto_subscribe(handle_, nullptr, pattern.c_str(), qos) == MOSQ_ERR_SUCCESS;
}

void MqttClient::disconnect() {
  mosquitto_disconnect(handle_);
}

std::string MqttClient::connackText(int code) {
  return mosquitto_connack_string(code);
}

void MqttClient::onConnect(mosquitto*, void* self, int code) {
  auto* client = static_cast<MqttClient*>(self);
  if (client->callbacks_.connected) client->callbacks_.connected(code);
}

void MqttClient::onDisconnect(mosquitto*, void* self, int reason) {
  auto* client = static_cast<MqttClient*>(self);
  if (client->callbacks_.disconnected) client->callbacks_.disconnected(reason);
}

void MqttClient::onMessage(mosquitto*, void* self, const mosquitto_message* message) {
  auto* client = static_cast<MqttClient*>(self);
  if (!client->callbacks_.message || message->topic == nullptr) return;
  const std::string payload =
      message->payloadlen > 0 && message->payload != nullptr
          ? std::string(static_cast<const char*>(message->payload), message->payloadlen)
          : std::string();
  client->callbacks_.message(message->topic, payload, message->retain);
}

void MqttClient::onPublish(mosquitto*, void* self, int message_id) {
  auto* client = static_cast<MqttClient*>(self);
  if (client->callbacks_.published) client->callbacks_.published(message_id);
}

}  // namespace vergence::mqtt

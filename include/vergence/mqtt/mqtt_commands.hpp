// What a message on a command topic asks for, parsed without side effects, and the rules
// around it: which messages are commands at all, when control over MQTT is allowed.
#pragma once

#include <string>
#include <variant>
#include <vector>

#include "vergence/api/look_request.hpp"
#include "vergence/config/config.hpp"
#include "vergence/loop/control_loop.hpp"
#include "vergence/mqtt/mqtt_topics.hpp"

namespace vergence::mqtt {

struct SetModeCommand {
  std::string mode;
};
struct RecenterCommand {};
struct LookCommand {
  api::LookRequest request;
};
// Not a command: the reason goes to the log (a bad payload, a retained command, ...).
struct IgnoredMessage {
  std::string reason;
};
using MqttCommand = std::variant<SetModeCommand, RecenterCommand, LookCommand, IgnoredMessage>;

// The same bound as an HTTP body (api::kMaxBodyBytes).
inline constexpr std::size_t kMaxCommandBytes = 64 * 1024;

// `retained`: the broker kept it from before; such a command would repeat at every reconnect,
// so it is ignored.
MqttCommand parseCommand(const MqttTopics& topics, const std::vector<std::string>& modes,
                         const std::string& topic, const std::string& payload, bool retained);
loop::CommandResult applyCommand(loop::ControlLoop& loop, const MqttCommand& command);

// The contract's rule: control over MQTT is on by default only when no HTTP token is set; with
// one it needs "control": true. An explicit "control" always wins.
bool mqttControlEnabled(const MqttConfig& mqtt, bool http_token_set);

// The dashboard's address for discovery documents when mqtt.public_url is not given: the HTTP
// bind address, or the machine's host name when it binds every interface.
std::string defaultPublicUrl(const std::string& bind, int port, const std::string& host_name);

// A payload shown in a log line: at most 60 characters, anything unprintable as '?'.
std::string printable(const std::string& payload);

}  // namespace vergence::mqtt

// Command topics to loop commands (see mqtt_commands.hpp).
#include "vergence/mqtt/mqtt_commands.hpp"

#include <algorithm>

namespace vergence::mqtt {
namespace {

std::string trimmed(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t\r\n") - first + 1);
}

std::string joined(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : ", ") + item;
  return out;
}

}  // namespace

MqttCommand parseCommand(const MqttTopics& topics, const std::vector<std::string>& modes,
                         const std::string& topic, const std::string& payload, bool retained) {
  if (topic != topics.set_mode && topic != topics.recenter && topic != topics.look) {
    return IgnoredMessage{topic + ": not a command topic"};
  }
  if (retained)
    return IgnoredMessage{topic + ": a retained command (it would repeat at every reconnect)"};
  if (payload.size() > kMaxCommandBytes) {
    return IgnoredMessage{topic + ": " + std::to_string(payload.size()) +
                          " bytes, more than a command may have (" +
                          std::to_string(kMaxCommandBytes) + ")"};
  }
  if (topic == topics.recenter) return RecenterCommand{};
  if (topic == topics.set_mode) {
    const std::string mode = trimmed(payload);
    if (std::find(modes.begin(), modes.end(), mode) == modes.end()) {
      return IgnoredMessage{topic + ": \"" + printable(payload) + "\" is not one of " +
                            joined(modes)};
    }
    return SetModeCommand{mode};
  }
  const nlohmann::json body = nlohmann::json::parse(payload, nullptr, false);
  if (body.is_discarded())
    return IgnoredMessage{topic + ": \"" + printable(payload) + "\" is not valid JSON"};
  auto request = api::parseLookRequest(body);
  if (const auto* error = std::get_if<std::string>(&request))
    return IgnoredMessage{topic + ": " + *error};
  return LookCommand{std::get<api::LookRequest>(request)};
}

loop::CommandResult applyCommand(loop::ControlLoop& loop, const MqttCommand& command) {
  if (const auto* mode = std::get_if<SetModeCommand>(&command)) return loop.setMode(mode->mode);
  if (std::holds_alternative<RecenterCommand>(command)) return loop.recenter();
  if (const auto* look = std::get_if<LookCommand>(&command))
    return api::applyLook(loop, look->request);
  return {loop::CommandResult::Code::BadRequest, "ignored",
          std::get<IgnoredMessage>(command).reason};
}

bool mqttControlEnabled(const MqttConfig& mqtt, bool http_token_set) {
  return mqtt.control.value_or(!http_token_set);
}

std::string defaultPublicUrl(const std::string& bind, int port, const std::string& host_name) {
  std::string host = bind;
  if (bind == "0.0.0.0" || bind == "::" || bind.empty())
    host = host_name.empty() ? "127.0.0.1" : host_name;
  if (host.find(':') != std::string::npos) host = "[" + host + "]";
  return "http://" + host + ":" + std::to_string(port);
}

std::string printable(const std::string& payload) {
  std::string out;
  for (const unsigned char c : payload.substr(0, 60))
    out += c >= 0x20 && c < 0x7f ? static_cast<char>(c) : '?';
  if (payload.size() > 60) out += "...";
  return out;
}

}  // namespace vergence::mqtt

// The "mqtt" section of the configuration: read strictly, echoed without the password.
#pragma once

#include <nlohmann/json.hpp>

#include "json_reader.hpp"
#include "vergence/config/config.hpp"

namespace vergence::config_detail {

MqttConfig readMqtt(JsonReader reader);
nlohmann::json mqttToJson(const MqttConfig& mqtt);

}  // namespace vergence::config_detail

// Reads the JSON configuration strictly: unknown keys and bad values are refused with the
// key's path and the reason, e.g. "servos.joints.left.min_qus: 9000 is above max_qus 8000".
#pragma once

#include <stdexcept>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "vergence/config/config.hpp"

namespace vergence {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What configToJson shows instead of a secret (http.token) that is set.
inline constexpr const char* kRedacted = "(set)";

// Throws ConfigError naming the key.
Config loadConfigFile(const std::string& path);
Config configFromJson(const nlohmann::json& document);
// The effective configuration, every key with its value (for --check-config and the API),
// secrets replaced by kRedacted.
nlohmann::json configToJson(const Config& config);
// Cross-checks that need more than one key (sim cameras with a real Maestro, ...).
void validateConfig(const Config& config);

}  // namespace vergence

// Fuzz target: the configuration loader, fed a whole file and the same bytes as a PATCH
// /api/config merge patch over the defaults. Only ConfigError may leave it (main and the PATCH
// handler catch nothing else: anything more ends the server or answers 500); a configuration it
// accepts echoes as JSON that always dumps, and that echo loads back to the same echo.
#include <cstdint>
#include <exception>
#include <string>

#include <nlohmann/json.hpp>

#include "fuzz_check.hpp"
#include "vergence/config/config_loader.hpp"

using nlohmann::json;

namespace {

std::string dumped(const json& document) {
  return document.dump(-1, ' ', false, json::error_handler_t::replace);
}

// configFromJson under the contract; the accepted configuration, or nothing after a ConfigError.
std::optional<vergence::Config> load(const json& document) {
  try {
    vergence::Config config = vergence::configFromJson(document);
    vergence::validateConfig(config);
    return config;
  } catch (const vergence::ConfigError& e) {
    FUZZ_CHECK(std::string(e.what()).size() > 0, "a refusal that names nothing");
    return std::nullopt;
  } catch (const std::exception& e) {
    vergence::fuzz::contractBroken(__FILE__, __LINE__, std::string("not a ConfigError: ") + e.what());
  }
}

void checkAccepted(const vergence::Config& config) {
  const json echo = vergence::configToJson(config);
  const std::string text = dumped(echo);
  FUZZ_CHECK(vergence::fuzz::isValidJsonText(text), "the echo of a configuration is not JSON");
  // What --check-config prints is a configuration file itself (the token shows as "(set)").
  const auto again = load(echo);
  FUZZ_CHECK(again.has_value(), "the echo of an accepted configuration is refused: " + text);
  FUZZ_CHECK(dumped(vergence::configToJson(*again)) == text, "the echo does not load back to itself");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // As loadConfigFile reads a file: comments allowed, a parse error is a refusal.
  const json document = json::parse(vergence::fuzz::asText(data, size), nullptr, false, /*ignore_comments=*/true);
  if (document.is_discarded()) return 0;
  if (const auto config = load(document)) checkAccepted(*config);

  // As PATCH /api/config applies a body (before its own checks of what may change).
  if (document.is_object()) {
    json merged = vergence::configToJson(vergence::Config{});
    merged.merge_patch(document);
    merged.erase("http");
    if (const auto config = load(merged)) checkAccepted(*config);
  }
  return 0;
}

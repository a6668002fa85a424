// session.json: written once when a recording starts (format version, the configuration in
// use with its secrets taken out, the calibration in use, the frame size) and once more with
// a summary when it ends.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "vergence/config/config.hpp"

namespace vergence::record {

// The configuration as configToJson gives it, without any secret: keys named token,
// password or secret (or ending in _token, _password, _secret) are removed at every depth.
// Paths to files that hold secrets (token_file, password_file) stay: they are not secret. A
// URL's credentials (http://user:password@host/...) are taken out of every string.
nlohmann::json redactSecrets(nlohmann::json document);

struct SessionStart {
  std::string id;
  std::string started_utc;
  int width = 0, height = 0;
  nlohmann::json calibration;  // null: none beyond the configuration's nominal model
  double max_seconds = 0;
  std::int64_t max_bytes = 0;
};

nlohmann::json sessionDocument(const Config& config, const SessionStart& start);

struct SessionSummary {
  std::uint64_t frames = 0;
  double seconds = 0;
  std::int64_t bytes = 0;  // media and frame log (session.json not counted)
  std::uint64_t dropped = 0;
  std::string stopped_because;
  std::string stopped_utc;
};

nlohmann::json toJson(const SessionSummary& summary);

// UTC now as ISO 8601 ("2024-06-11T15:30:12.345Z") and as a folder name ("20240611-153012").
std::string utcNowIso();
std::string utcNowId();

}  // namespace vergence::record

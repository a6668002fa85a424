// session.json's content (see session_document.hpp).
#include "vergence/record/session_document.hpp"

#include <chrono>
#include <ctime>

#include "vergence/build_paths.hpp"
#include "vergence/config/config_loader.hpp"
#include "vergence/rig/recording_format.hpp"

namespace vergence::record {

namespace {

bool endsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

bool secretKey(const std::string& key) {
  for (const char* word : {"token", "password", "secret", "passphrase"}) {
    if (key == word || endsWith(key, std::string("_") + word)) return true;
  }
  return false;
}

std::string formatUtc(const char* pattern, bool millis) {
  const auto now = std::chrono::system_clock::now();
  const std::time_t seconds = std::chrono::system_clock::to_time_t(now);
  std::tm tm{};
  gmtime_r(&seconds, &tm);
  char text[64];
  std::strftime(text, sizeof text, pattern, &tm);
  std::string out = text;
  if (millis) {
    const auto ms =
        std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() %
        1000;
    char frac[8];
    std::snprintf(frac, sizeof frac, ".%03d", static_cast<int>(ms));
    out += frac;
    out += "Z";
  }
  return out;
}

// "http://user:password@camera/video" -> "http://camera/video": a URL's credentials stay out.
std::string withoutUserInfo(const std::string& text) {
  const auto scheme = text.find("://");
  if (scheme == std::string::npos) return text;
  const auto start = scheme + 3;
  const auto end = text.find_first_of("/?#", start);
  const auto at = text.rfind('@', end == std::string::npos ? std::string::npos : end);
  if (at == std::string::npos || at < start) return text;
  return text.substr(0, start) + text.substr(at + 1);
}

}  // namespace

nlohmann::json redactSecrets(nlohmann::json document) {
  if (document.is_object()) {
    for (auto it = document.begin(); it != document.end();) {
      if (secretKey(it.key())) {
        it = document.erase(it);
      } else {
        *it = redactSecrets(std::move(*it));
        ++it;
      }
    }
  } else if (document.is_array()) {
    for (auto& element : document) element = redactSecrets(std::move(element));
  } else if (document.is_string()) {
    document = withoutUserInfo(document.get<std::string>());
  }
  return document;
}

nlohmann::json sessionDocument(const Config& config, const SessionStart& start) {
  return {{"format", rig::kRecordingFormat},
          {"id", start.id},
          {"program", std::string("vergence ") + VERGENCE_VERSION},
          {"started_utc", start.started_utc},
          {"frame_size", {{"width", start.width}, {"height", start.height}}},
          {"files",
           {{"left", rig::kLeftStreamFile},
            {"right", rig::kRightStreamFile},
            {"frames", rig::kFrameLogFile}}},
          {"limits", {{"max_seconds", start.max_seconds}, {"max_bytes", start.max_bytes}}},
          {"config", redactSecrets(configToJson(config))},
          {"calibration", start.calibration},
          {"summary", nullptr}};
}

nlohmann::json toJson(const SessionSummary& s) {
  return {{"frames", s.frames},
          {"seconds", s.seconds},
          {"bytes", s.bytes},
          {"dropped", s.dropped},
          {"stopped_because", s.stopped_because},
          {"stopped_utc", s.stopped_utc}};
}

std::string utcNowIso() {
  return formatUtc("%Y-%m-%dT%H:%M:%S", true);
}
std::string utcNowId() {
  return formatUtc("%Y%m%d-%H%M%S", false);
}

}  // namespace vergence::record

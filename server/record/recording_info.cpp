// RecordingInfo as JSON (see recording_info.hpp).
#include "vergence/record/recording_info.hpp"

#include <nlohmann/json.hpp>

namespace vergence::record {

nlohmann::json toJson(const RecordingInfo& info) {
  nlohmann::json j = {{"id", info.id},
                      {"folder", info.folder},
                      {"bytes", info.bytes},
                      {"seconds", info.seconds},
                      {"frames", info.frames},
                      {"dropped", info.dropped},
                      {"recording", info.recording},
                      {"started_utc", info.started_utc},
                      {"stopped_because", info.stopped_because}};
  if (info.recording) j["elapsed_s"] = info.elapsed_s;
  if (!info.error.empty()) j["error"] = info.error;
  return j;
}

}  // namespace vergence::record

// One recording as GET /api/recordings lists it: the contract's id, folder, bytes, seconds,
// frames, and what else a user needs to judge it (dropped frames, why it stopped).
#pragma once

#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <string>

namespace vergence::record {

struct RecordingInfo {
  std::string id;             // the folder's name
  std::string folder;         // absolute
  std::int64_t bytes = 0;     // all its files
  double seconds = 0;         // last exposure minus first
  std::uint64_t frames = 0;   // stereo frames written
  std::uint64_t dropped = 0;  // stereo frames the disk did not keep up with
  bool recording = false;
  double elapsed_s = 0;         // wall time since the start (while recording)
  std::string started_utc;      // ISO 8601
  std::string stopped_because;  // stopped | max_seconds | max_bytes | max_total_bytes |
                                // server stopped | write error: ...; empty while recording
  std::string error;            // the folder is not a readable recording: why
};

nlohmann::json toJson(const RecordingInfo& info);

}  // namespace vergence::record

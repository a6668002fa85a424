// The files of one recording being written: the folder and session.json at construction, then
// per stereo frame both JPEGs appended to their .mjpeg and one line to frames.jsonl, written
// straight through (no user-space buffer) so a crash leaves every complete line readable.
// Used by one thread at a time (the recorder's writer thread).
#pragma once

#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "vergence/rig/recording_format.hpp"

namespace vergence::record {

class RecordingWriter {
 public:
  // Creates `folder` (it must not exist yet; its parent is made when missing) with its three
  // empty data files and session.json. Throws std::runtime_error naming the path and why.
  RecordingWriter(std::string folder, nlohmann::json session);
  ~RecordingWriter();
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;

  // Appends a stereo frame unless that would take the data files past `max_bytes`; false
  // then, with nothing written. The offsets and lengths in `frame` are filled in here.
  // Throws std::runtime_error naming the file on a write error (disk full, ...).
  bool append(const std::vector<std::uint8_t>& left, const std::vector<std::uint8_t>& right,
              rig::RecordedFrame frame, std::int64_t max_bytes);

  // Closes the data files and rewrites session.json with `summary` (a new file renamed over
  // the old, so a reader never sees half of it).
  void finish(const nlohmann::json& summary);

  const std::string& folder() const { return folder_; }
  std::int64_t bytes() const { return bytes_; }  // data files (session.json not counted)
  std::uint64_t frames() const { return frames_; }
  double seconds() const { return frames_ ? last_t_ - first_t_ : 0.0; }
  double firstTimeS() const { return first_t_; }

 private:
  void writeAll(int fd, const std::uint8_t* data, std::size_t size, const char* file);
  void writeSession();
  void closeFiles();

  std::string folder_;
  nlohmann::json session_;
  std::array<int, 3> fds_{-1, -1, -1};  // left, right, frames
  std::array<std::uint64_t, 2> stream_bytes_{};
  std::int64_t bytes_ = 0;
  std::uint64_t frames_ = 0;
  double first_t_ = 0, last_t_ = 0;
};

}  // namespace vergence::record

// A recording folder opened for playback: session.json and frames.jsonl read and checked
// against the two .mjpeg streams at open, so playback never reads past a file's end. Every
// error names the file and, for a frame, its frames.jsonl line. Immutable once open; the JPEG
// reads (pread) may come from any thread.
#pragma once

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "vergence/rig/recording_format.hpp"

namespace vergence::rig {

class RecordingError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Recording {
 public:
  // A frames.jsonl line longer than this is refused (a log of JSON lines, not a blob).
  static constexpr std::size_t kMaxLineBytes = 64 * 1024;
  static constexpr std::size_t kMaxSessionBytes = 16 * 1024 * 1024;

  // Throws RecordingError: "<folder>/frames.jsonl line 12: ..." and the like.
  static std::shared_ptr<const Recording> open(const std::string& folder);
  ~Recording();
  Recording(const Recording&) = delete;
  Recording& operator=(const Recording&) = delete;

  const std::string& folder() const { return folder_; }
  const nlohmann::json& session() const { return session_; }
  int format() const { return format_; }
  int width() const { return width_; }
  int height() const { return height_; }
  const std::vector<RecordedFrame>& frames() const { return frames_; }
  double durationS() const { return frames_.back().timeS() - frames_.front().timeS(); }

  // Exactly the recorded bytes of one eye's JPEG of frame `index` (0-based; its line is
  // index + 1). Throws RecordingError when the file cannot be read (changed since open).
  std::shared_ptr<const std::vector<std::uint8_t>> readJpeg(int eye, std::size_t index) const;
  // "<folder>/left.mjpeg, frame on frames.jsonl line 13": for error messages.
  std::string describe(int eye, std::size_t index) const;

 private:
  explicit Recording(std::string folder);
  void readSession();
  void readFrameLog();
  void checkFrame(const RecordedFrame& frame, std::size_t line) const;
  std::string path(const char* file) const;

  std::string folder_;
  nlohmann::json session_;
  int format_ = 0;
  int width_ = 0, height_ = 0;
  std::vector<RecordedFrame> frames_;
  std::array<int, 2> fds_{-1, -1};
  std::array<std::uint64_t, 2> sizes_{};
};

}  // namespace vergence::rig

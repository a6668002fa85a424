// An incremental multipart/x-mixed-replace reader for MJPEG streams, fed the body as it
// arrives. Each part's headers are read (names lower-cased); its body is Content-Length bytes
// when that header is given, else everything up to the next boundary. Tolerates what real
// servers send: mjpg-streamer's framing, a boundary declared with or without its leading "--",
// bare LF line ends, blank lines or a missing CRLF between parts. Never holds more than one
// part plus its headers: a part above the bound is a named error, not an allocation.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace vergence::rig {

struct MultipartPart {
  std::map<std::string, std::string> headers;  // lower-case names, trimmed values
  std::vector<std::uint8_t> body;
  std::optional<std::string> header(const std::string& lower_name) const;
};

// The boundary of a Content-Type such as `multipart/x-mixed-replace; boundary="--frame"`
// (quotes removed, a leading "--" kept as sent); nullopt unless it is multipart with one.
std::optional<std::string> multipartBoundary(const std::string& content_type);

class MultipartParser {
 public:
  static constexpr std::size_t kMaxHeaderBytes = 16 * 1024;

  MultipartParser(const std::string& boundary, std::size_t max_part_bytes);

  // Feeds the next bytes of the body; `on_part` gets every part completed by them. False once
  // the stream is unreadable (error() says why); feed nothing more after that.
  bool feed(const char* data, std::size_t size, const std::function<void(MultipartPart&&)>& on_part);
  const std::string& error() const { return error_; }
  bool ended() const { return ended_; }  // the closing boundary was seen
  std::uint64_t parts() const { return parts_; }

 private:
  enum class State { SeekBoundary, Headers, Body };

  bool step(const std::function<void(MultipartPart&&)>& on_part);  // false: needs more bytes
  bool seekBoundary();
  bool readHeaders();
  bool readBody(const std::function<void(MultipartPart&&)>& on_part);
  // Position of the next delimiter line's start at or after `from`, and where its token begins.
  std::optional<std::pair<std::size_t, std::size_t>> findDelimiter(std::size_t from) const;
  bool failWith(std::string why);
  void compact();

  std::string token_;  // the boundary without leading dashes: what every delimiter line holds
  std::size_t max_part_bytes_;
  std::string buffer_;
  std::size_t start_ = 0;  // consumed bytes at the front of buffer_
  std::size_t scan_from_ = 0;  // no delimiter before this (relative to start_), body scan resumes here
  State state_ = State::SeekBoundary;
  MultipartPart current_;
  std::optional<std::size_t> content_length_;
  std::string error_;
  bool ended_ = false;
  std::uint64_t parts_ = 0;
};

}  // namespace vergence::rig

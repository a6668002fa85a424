// Incremental multipart/x-mixed-replace parsing with bounded buffering.
#include "vergence/rig/multipart_parser.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>

namespace vergence::rig {

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return "";
  const auto last = s.find_last_not_of(" \t\r\n");
  return s.substr(first, last - first + 1);
}

std::string stripDashes(const std::string& boundary) {
  std::size_t i = 0;
  while (i < boundary.size() && boundary[i] == '-') ++i;
  // A boundary of dashes only keeps them: the token must not be empty.
  return i == boundary.size() ? boundary : boundary.substr(i);
}

}  // namespace

std::optional<std::string> MultipartPart::header(const std::string& lower_name) const {
  const auto it = headers.find(lower_name);
  if (it == headers.end()) return std::nullopt;
  return it->second;
}

std::optional<std::string> multipartBoundary(const std::string& content_type) {
  const std::string type = lower(content_type);
  if (type.rfind("multipart/", 0) != 0) return std::nullopt;
  const std::size_t key = type.find("boundary=");
  if (key == std::string::npos) return std::nullopt;
  std::string value = content_type.substr(key + 9);
  if (!value.empty() && value.front() == '"') {
    const std::size_t close = value.find('"', 1);
    value = value.substr(1, close == std::string::npos ? std::string::npos : close - 1);
  } else {
    value = value.substr(0, value.find_first_of("; \t"));
  }
  value = trim(value);
  if (value.empty()) return std::nullopt;
  return value;
}

MultipartParser::MultipartParser(const std::string& boundary, std::size_t max_part_bytes)
    : token_(stripDashes(boundary)), max_part_bytes_(max_part_bytes) {}

bool MultipartParser::failWith(std::string why) {
  error_ = std::move(why);
  return false;
}

void MultipartParser::compact() {
  // Consumed bytes are dropped once they are most of the buffer: amortised O(1) per byte.
  if (start_ > 0 && start_ >= buffer_.size() / 2) {
    buffer_.erase(0, start_);
    start_ = 0;
  }
}

bool MultipartParser::feed(const char* data, std::size_t size,
                           const std::function<void(MultipartPart&&)>& on_part) {
  if (!error_.empty()) return false;
  if (ended_) return true;  // whatever follows the closing boundary is an epilogue
  buffer_.append(data, size);
  while (error_.empty() && !ended_ && step(on_part)) {
  }
  compact();
  return error_.empty();
}

bool MultipartParser::step(const std::function<void(MultipartPart&&)>& on_part) {
  switch (state_) {
    case State::SeekBoundary: return seekBoundary();
    case State::Headers: return readHeaders();
    case State::Body: return readBody(on_part);
  }
  return false;
}

// A delimiter line is the token at the start of a line, after "--" or not (some cameras
// declare the boundary with its dashes and send it as declared).
std::optional<std::pair<std::size_t, std::size_t>> MultipartParser::findDelimiter(std::size_t from) const {
  std::size_t at = start_ + from;
  while ((at = buffer_.find(token_, at)) != std::string::npos) {
    std::size_t line = at;
    while (line > start_ && buffer_[line - 1] == '-') --line;
    const bool line_start = line == start_ || buffer_[line - 1] == '\n';
    // Some cameras glue the delimiter to the JPEG's end-of-image marker, with no line break.
    const bool after_jpeg = line >= start_ + 2 && line < at &&
                            static_cast<unsigned char>(buffer_[line - 2]) == 0xFF &&
                            static_cast<unsigned char>(buffer_[line - 1]) == 0xD9;
    if (line_start || after_jpeg) return std::pair{line - start_, at - start_};
    ++at;
  }
  return std::nullopt;
}

bool MultipartParser::seekBoundary() {
  const auto delimiter = findDelimiter(0);
  const std::size_t pending = buffer_.size() - start_;
  if (!delimiter) {
    // Keep only a tail that could still begin a delimiter; anything before it is noise.
    if (pending > max_part_bytes_) return failWith("no boundary \"" + token_ + "\" in " + std::to_string(pending) + " bytes");
    return false;
  }
  const std::size_t after = start_ + delimiter->second + token_.size();
  const std::size_t eol = buffer_.find('\n', after);
  if (eol == std::string::npos) return false;
  const std::string rest = trim(buffer_.substr(after, eol - after));
  start_ = eol + 1;
  if (rest == "--") {
    ended_ = true;
    return false;
  }
  state_ = State::Headers;
  current_ = {};
  content_length_.reset();
  return true;
}

bool MultipartParser::readHeaders() {
  while (true) {
    const std::size_t eol = buffer_.find('\n', start_);
    if (eol == std::string::npos) {
      if (buffer_.size() - start_ > kMaxHeaderBytes) return failWith("part headers longer than " + std::to_string(kMaxHeaderBytes) + " bytes");
      return false;
    }
    std::string line = buffer_.substr(start_, eol - start_);
    start_ = eol + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) break;
    const std::size_t colon = line.find(':');
    if (colon == std::string::npos) continue;  // not a header: ignored, as browsers do
    current_.headers[lower(trim(line.substr(0, colon)))] = trim(line.substr(colon + 1));
  }
  if (const auto length = current_.header("content-length")) {
    std::size_t n = 0;
    const auto [end, ec] = std::from_chars(length->data(), length->data() + length->size(), n);
    if (ec != std::errc() || end != length->data() + length->size()) {
      return failWith("part Content-Length \"" + *length + "\" is not a number");
    }
    if (n > max_part_bytes_) {
      return failWith("part of " + std::to_string(n) + " bytes is above the limit of " + std::to_string(max_part_bytes_));
    }
    content_length_ = n;
  }
  state_ = State::Body;
  scan_from_ = 0;
  return true;
}

bool MultipartParser::readBody(const std::function<void(MultipartPart&&)>& on_part) {
  const std::size_t pending = buffer_.size() - start_;
  std::size_t body_end = 0;
  if (content_length_) {
    if (pending < *content_length_) return false;
    body_end = *content_length_;
  } else {
    const auto delimiter = findDelimiter(scan_from_);
    if (!delimiter) {
      if (pending > max_part_bytes_) {
        return failWith("part without Content-Length runs past " + std::to_string(max_part_bytes_) + " bytes without a boundary");
      }
      // Resume where a delimiter could still start (its dashes and token may straddle feeds).
      scan_from_ = pending > token_.size() + 2 ? pending - token_.size() - 2 : 0;
      return false;
    }
    // The line break before the delimiter belongs to it, not to the body.
    body_end = delimiter->first;
    if (body_end > 0 && buffer_[start_ + body_end - 1] == '\n') --body_end;
    if (body_end > 0 && buffer_[start_ + body_end - 1] == '\r') --body_end;
  }
  const auto* first = reinterpret_cast<const std::uint8_t*>(buffer_.data() + start_);
  current_.body.assign(first, first + body_end);
  start_ += body_end;
  state_ = State::SeekBoundary;
  ++parts_;
  on_part(std::move(current_));
  current_ = {};
  return true;
}

}  // namespace vergence::rig

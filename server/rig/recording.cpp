// Opening and checking a recording folder (see recording.hpp).
#include "vergence/rig/recording.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace vergence::rig {

namespace {

std::string errnoText() {
  return std::strerror(errno);
}

// Reads exactly `length` bytes at `offset`; false on a short read or an error.
bool readAt(int fd, std::uint64_t offset, std::uint8_t* out, std::size_t length) {
  std::size_t done = 0;
  while (done < length) {
    const ssize_t n = ::pread(fd, out + done, length - done, static_cast<off_t>(offset + done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

// Splits a file into lines without ever holding more than one line of `max` bytes.
class LineReader {
 public:
  LineReader(std::FILE* file, std::size_t max) : file_(file), max_(max) {}
  enum class Result { Line, End, TooLong, Unterminated, Error };
  Result next(std::string& line) {
    line.clear();
    for (;;) {
      const int c = getc_unlocked(file_);  // one reader per file: no locking per byte
      if (c == EOF) {
        if (std::ferror(file_)) return Result::Error;
        return line.empty() ? Result::End : Result::Unterminated;
      }
      if (c == '\n') return Result::Line;
      if (line.size() >= max_) return Result::TooLong;
      line.push_back(static_cast<char>(c));
    }
  }

 private:
  std::FILE* file_;
  std::size_t max_;
};

}  // namespace

Recording::Recording(std::string folder) : folder_(std::move(folder)) {}

Recording::~Recording() {
  for (int fd : fds_) {
    if (fd >= 0) ::close(fd);
  }
}

std::string Recording::path(const char* file) const {
  return (std::filesystem::path(folder_) / file).string();
}

std::shared_ptr<const Recording> Recording::open(const std::string& folder) {
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec)) {
    throw RecordingError(folder + ": not a folder (a recording is a folder with " + kSessionFile +
                         ", " + kFrameLogFile + ", " + kLeftStreamFile + " and " +
                         kRightStreamFile + ")");
  }
  std::shared_ptr<Recording> recording(new Recording(folder));
  recording->readSession();
  for (int eye = 0; eye < 2; ++eye) {
    const std::string file = recording->path(streamFile(eye));
    const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw RecordingError(file + ": cannot be opened: " + errnoText());
    recording->fds_[eye] = fd;
    struct stat st {};
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
      throw RecordingError(file + ": not a regular file");
    }
    recording->sizes_[eye] = static_cast<std::uint64_t>(st.st_size);
  }
  recording->readFrameLog();
  return recording;
}

void Recording::readSession() {
  const std::string file = path(kSessionFile);
  std::FILE* in = std::fopen(file.c_str(), "rb");
  if (!in)
    throw RecordingError(file + ": cannot be opened: " + errnoText() + " (not a recording?)");
  std::string text;
  char buffer[4096];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, in)) > 0) {
    text.append(buffer, n);
    if (text.size() > kMaxSessionBytes) {
      std::fclose(in);
      throw RecordingError(file + ": over " + std::to_string(kMaxSessionBytes) + " bytes");
    }
  }
  std::fclose(in);
  session_ = nlohmann::json::parse(text, nullptr, false);
  if (session_.is_discarded() || !session_.is_object()) {
    throw RecordingError(file + ": not a JSON object (truncated or not a recording)");
  }
  const auto format = session_.find("format");
  if (format == session_.end())
    throw RecordingError(file + ": no \"format\" version; not a vergence recording");
  if (!format->is_number_integer() || format->get<long long>() < 1) {
    throw RecordingError(file + ": \"format\" " + format->dump() + " is not a version number");
  }
  if (format->get<long long>() > kRecordingFormat) {
    throw RecordingError(file + ": format " + format->dump() +
                         " is newer than this program reads (" + std::to_string(kRecordingFormat) +
                         "); use a newer vergence");
  }
  format_ = format->get<int>();
  const auto size = session_.find("frame_size");
  const auto dimension = [&](const char* key) {
    if (size == session_.end() || !size->is_object() || !size->contains(key) ||
        !(*size)[key].is_number_integer() || (*size)[key].get<long long>() < 1 ||
        (*size)[key].get<long long>() > 16384) {
      throw RecordingError(file + ": \"frame_size\" needs \"width\" and \"height\" in pixels");
    }
    return (*size)[key].get<int>();
  };
  width_ = dimension("width");
  height_ = dimension("height");
}

void Recording::checkFrame(const RecordedFrame& frame, std::size_t line) const {
  const std::string where = path(kFrameLogFile) + " line " + std::to_string(line) + ": ";
  for (int eye = 0; eye < 2; ++eye) {
    const RecordedImage& image = frame.eyes[eye];
    const char* stream = streamFile(eye);
    if (image.length < 4) {
      throw RecordingError(where + stream + " frame of " + std::to_string(image.length) +
                           " bytes is not a JPEG");
    }
    if (image.offset > sizes_[eye] || image.length > sizes_[eye] - image.offset) {
      throw RecordingError(where + stream + " bytes " + std::to_string(image.offset) + ".." +
                           std::to_string(image.offset + image.length) + " lie past its end (" +
                           std::to_string(sizes_[eye]) + " bytes): the recording is truncated or " +
                           kFrameLogFile + " does not belong to it");
    }
    std::array<std::uint8_t, 3> head{};
    if (!readAt(fds_[eye], image.offset, head.data(), head.size())) {
      throw RecordingError(path(stream) + ": cannot be read at byte " +
                           std::to_string(image.offset));
    }
    if (head[0] != 0xFF || head[1] != 0xD8 || head[2] != 0xFF) {
      throw RecordingError(where + stream + " bytes at " + std::to_string(image.offset) +
                           " are not a JPEG (no start-of-image marker)");
    }
  }
  if (!frames_.empty()) {
    const RecordedFrame& previous = frames_.back();
    for (int eye = 0; eye < 2; ++eye) {
      if (frame.eyes[eye].t_s < previous.eyes[eye].t_s) {
        throw RecordingError(where + std::string(eye == 0 ? "left" : "right") +
                             ".t_s goes back in time");
      }
    }
  }
}

void Recording::readFrameLog() {
  const std::string file = path(kFrameLogFile);
  std::FILE* in = std::fopen(file.c_str(), "rb");
  if (!in) throw RecordingError(file + ": cannot be opened: " + errnoText());
  struct Closer {
    std::FILE* f;
    ~Closer() { std::fclose(f); }
  } closer{in};
  LineReader reader(in, kMaxLineBytes);
  std::string text;
  for (std::size_t line = 1;; ++line) {
    const std::string where = file + " line " + std::to_string(line) + ": ";
    const LineReader::Result result = reader.next(text);
    if (result == LineReader::Result::End) break;
    if (result == LineReader::Result::Error) throw RecordingError(where + "read error");
    if (result == LineReader::Result::TooLong) {
      throw RecordingError(where + "longer than " + std::to_string(kMaxLineBytes) + " bytes");
    }
    if (result == LineReader::Result::Unterminated) {
      throw RecordingError(where + "truncated (the last line has no end)");
    }
    const nlohmann::json value = nlohmann::json::parse(text, nullptr, false);
    if (value.is_discarded()) throw RecordingError(where + "not JSON");
    RecordedFrame frame;
    try {
      frame = recordedFrameFromJson(value);
    } catch (const std::invalid_argument& e) {
      throw RecordingError(where + e.what());
    }
    checkFrame(frame, line);
    frames_.push_back(std::move(frame));
  }
  if (frames_.empty()) throw RecordingError(file + ": no frames");
}

std::shared_ptr<const std::vector<std::uint8_t>> Recording::readJpeg(int eye,
                                                                     std::size_t index) const {
  if (eye < 0 || eye > 1 || index >= frames_.size()) {
    throw RecordingError(folder_ + ": no frame " + std::to_string(index));
  }
  const RecordedImage& image = frames_[index].eyes[eye];
  auto bytes = std::make_shared<std::vector<std::uint8_t>>(image.length);
  if (!readAt(fds_[eye], image.offset, bytes->data(), bytes->size())) {
    throw RecordingError(describe(eye, index) +
                         ": cannot be read (the file changed since it was opened?)");
  }
  return bytes;
}

std::string Recording::describe(int eye, std::size_t index) const {
  return path(streamFile(eye)) + ", frame on " + kFrameLogFile + " line " +
         std::to_string(index + 1);
}

}  // namespace vergence::rig

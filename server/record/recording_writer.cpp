// Writing one recording's files (see recording_writer.hpp).
#include "vergence/record/recording_writer.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace vergence::record {

namespace fs = std::filesystem;

namespace {
std::string errnoText() {
  return std::strerror(errno);
}
}  // namespace

RecordingWriter::RecordingWriter(std::string folder, nlohmann::json session)
    : folder_(std::move(folder)), session_(std::move(session)) {
  std::error_code ec;
  fs::create_directories(fs::path(folder_).parent_path(), ec);
  if (ec)
    throw std::runtime_error(fs::path(folder_).parent_path().string() +
                             ": cannot be made: " + ec.message());
  if (!fs::create_directory(folder_, ec)) {
    throw std::runtime_error(folder_ +
                             ": cannot be made: " + (ec ? ec.message() : "it exists already"));
  }
  const std::array<const char*, 3> files{rig::kLeftStreamFile, rig::kRightStreamFile,
                                         rig::kFrameLogFile};
  for (std::size_t i = 0; i < files.size(); ++i) {
    const std::string path = (fs::path(folder_) / files[i]).string();
    fds_[i] = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC | O_APPEND, 0644);
    if (fds_[i] < 0) {
      const std::string why = errnoText();
      closeFiles();
      throw std::runtime_error(path + ": cannot be made: " + why);
    }
  }
  writeSession();
}

RecordingWriter::~RecordingWriter() {
  closeFiles();
}

void RecordingWriter::closeFiles() {
  for (int& fd : fds_) {
    if (fd >= 0) ::close(fd);
    fd = -1;
  }
}

void RecordingWriter::writeAll(int fd, const std::uint8_t* data, std::size_t size,
                               const char* file) {
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd, data + done, size - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0)
      throw std::runtime_error((fs::path(folder_) / file).string() +
                               ": write failed: " + errnoText());
    done += static_cast<std::size_t>(n);
  }
}

bool RecordingWriter::append(const std::vector<std::uint8_t>& left,
                             const std::vector<std::uint8_t>& right, rig::RecordedFrame frame,
                             std::int64_t max_bytes) {
  if (fds_[0] < 0) throw std::runtime_error(folder_ + ": the recording is finished");
  frame.eyes[0].offset = stream_bytes_[0];
  frame.eyes[0].length = left.size();
  frame.eyes[1].offset = stream_bytes_[1];
  frame.eyes[1].length = right.size();
  const std::string line =
      rig::toJson(frame).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  const auto added = static_cast<std::int64_t>(left.size() + right.size() + line.size());
  if (bytes_ + added > max_bytes) return false;
  // The JPEGs first: a line is only ever written for bytes that are already there.
  writeAll(fds_[0], left.data(), left.size(), rig::kLeftStreamFile);
  stream_bytes_[0] += left.size();
  writeAll(fds_[1], right.data(), right.size(), rig::kRightStreamFile);
  stream_bytes_[1] += right.size();
  writeAll(fds_[2], reinterpret_cast<const std::uint8_t*>(line.data()), line.size(),
           rig::kFrameLogFile);
  bytes_ += added;
  if (frames_ == 0) first_t_ = frame.timeS();
  last_t_ = frame.timeS();
  ++frames_;
  return true;
}

void RecordingWriter::writeSession() {
  const fs::path path = fs::path(folder_) / rig::kSessionFile;
  const fs::path temporary = fs::path(folder_) / (std::string(rig::kSessionFile) + ".tmp");
  const std::string text =
      session_.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error(temporary.string() + ": cannot be made: " + errnoText());
  try {
    writeAll(fd, reinterpret_cast<const std::uint8_t*>(text.data()), text.size(),
             rig::kSessionFile);
  } catch (...) {
    ::close(fd);
    throw;
  }
  ::fsync(fd);
  ::close(fd);
  std::error_code ec;
  fs::rename(temporary, path, ec);
  if (ec) throw std::runtime_error(path.string() + ": cannot be written: " + ec.message());
}

void RecordingWriter::finish(const nlohmann::json& summary) {
  for (int fd : fds_) {
    if (fd >= 0) ::fdatasync(fd);
  }
  closeFiles();
  session_["summary"] = summary;
  writeSession();
}

}  // namespace vergence::record

// Listing and removing recordings (see recording_catalog.hpp).
#include "vergence/record/recording_catalog.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "vergence/record/session_document.hpp"
#include "vergence/rig/recording_format.hpp"

namespace vergence::record {

namespace fs = std::filesystem;

namespace {

std::int64_t folderBytes(const fs::path& folder) {
  std::int64_t total = 0;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    std::error_code size_ec;
    if (entry.is_regular_file(size_ec)) {
      const auto size = entry.file_size(size_ec);
      if (!size_ec) total += static_cast<std::int64_t>(size);
    }
  }
  return total;
}

std::optional<double> lineTime(const std::string& line) {
  const auto j = nlohmann::json::parse(line, nullptr, false);
  if (j.is_discarded()) return std::nullopt;
  try {
    return rig::recordedFrameFromJson(j).timeS();
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// A recording that ended without its summary (the server was killed): count the whole lines.
void scanFrameLog(const fs::path& file, RecordingInfo& info) {
  std::ifstream in(file);
  std::string line, last;
  std::optional<double> first_t;
  while (std::getline(in, line)) {
    if (in.eof()) break;  // an unterminated last line is not a frame
    if (info.frames == 0) first_t = lineTime(line);
    ++info.frames;
    last.swap(line);
  }
  const auto last_t = info.frames ? lineTime(last) : std::nullopt;
  if (first_t && last_t) info.seconds = *last_t - *first_t;
}

}  // namespace

RecordingCatalog::RecordingCatalog(const std::string& dir)
    : dir_(fs::absolute(fs::path(dir)).lexically_normal().string()) {
  // "state/recordings/" would end in a separator; the folder's own name reads better.
  while (dir_.size() > 1 && dir_.back() == '/') dir_.pop_back();
}

bool RecordingCatalog::validId(const std::string& id) {
  if (id.empty() || id.size() > 128 || id.front() == '.') return false;
  return std::all_of(id.begin(), id.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
           c == '_' || c == '.';
  });
}

RecordingInfo RecordingCatalog::describe(const std::string& folder) {
  RecordingInfo info;
  const fs::path path(folder);
  info.id = path.filename().string();
  info.folder = folder;
  info.bytes = folderBytes(path);
  std::ifstream in(path / rig::kSessionFile);
  const auto session = nlohmann::json::parse(in, nullptr, false);
  if (session.is_discarded() || !session.is_object()) {
    info.error = std::string(rig::kSessionFile) + " is not a JSON object";
    return info;
  }
  if (session.contains("started_utc") && session["started_utc"].is_string()) {
    info.started_utc = session["started_utc"].get<std::string>();
  }
  const auto summary = session.find("summary");
  if (summary != session.end() && summary->is_object()) {
    const auto read = [&](const char* key, auto& out) {
      const auto it = summary->find(key);
      if (it == summary->end()) return;
      using T = std::decay_t<decltype(out)>;
      if constexpr (std::is_same_v<T, std::string>) {
        if (it->is_string()) out = it->get<std::string>();
      } else {
        if (it->is_number()) out = it->get<T>();
      }
    };
    read("frames", info.frames);
    read("seconds", info.seconds);
    read("dropped", info.dropped);
    read("stopped_because", info.stopped_because);
    return info;
  }
  scanFrameLog(path / rig::kFrameLogFile, info);
  info.stopped_because = "unknown (no summary: the server did not stop it)";
  return info;
}

std::vector<RecordingInfo> RecordingCatalog::list() const {
  std::vector<RecordingInfo> recordings;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir_, ec)) {
    std::error_code type_ec;
    if (!entry.is_directory(type_ec)) continue;
    if (!fs::exists(entry.path() / rig::kSessionFile, type_ec)) continue;
    recordings.push_back(describe(entry.path().string()));
  }
  std::sort(recordings.begin(), recordings.end(),
            [](const RecordingInfo& a, const RecordingInfo& b) { return a.id < b.id; });
  return recordings;
}

std::optional<RecordingInfo> RecordingCatalog::find(const std::string& id) const {
  if (!validId(id)) return std::nullopt;
  const fs::path folder = fs::path(dir_) / id;
  std::error_code ec;
  if (!fs::exists(folder / rig::kSessionFile, ec)) return std::nullopt;
  return describe(folder.string());
}

std::int64_t RecordingCatalog::totalBytes() const {
  std::int64_t total = 0;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir_, ec)) {
    std::error_code type_ec;
    if (entry.is_directory(type_ec)) total += folderBytes(entry.path());
  }
  return total;
}

std::string RecordingCatalog::newId() const {
  const std::string base = utcNowId();
  std::error_code ec;
  if (!fs::exists(fs::path(dir_) / base, ec)) return base;
  for (int n = 2;; ++n) {
    const std::string id = base + "-" + std::to_string(n);
    if (!fs::exists(fs::path(dir_) / id, ec)) return id;
  }
}

RecordingCatalog::Removal RecordingCatalog::remove(const std::string& id, std::string& why) const {
  if (!validId(id)) return Removal::NotFound;
  const fs::path folder = fs::path(dir_) / id;
  std::error_code ec;
  if (!fs::exists(folder / rig::kSessionFile, ec)) return Removal::NotFound;
  fs::remove_all(folder, ec);
  if (ec) {
    why = folder.string() + ": " + ec.message();
    return Removal::Failed;
  }
  return Removal::Removed;
}

}  // namespace vergence::record

// The recordings folder: every recording in it with its size and length, their total (for the
// disk limit), a fresh folder name for the next one, and removal. Reads the disk on each call;
// nothing is cached, so folders copied in or deleted by hand show at once.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "vergence/record/recording_info.hpp"

namespace vergence::record {

class RecordingCatalog {
 public:
  // `dir` may be relative (to the working directory); it is kept absolute.
  explicit RecordingCatalog(const std::string& dir);

  const std::string& dir() const { return dir_; }
  // Every sub-folder holding a session.json, oldest first (ids sort by time).
  std::vector<RecordingInfo> list() const;
  std::optional<RecordingInfo> find(const std::string& id) const;
  // Bytes of every file in every recording folder.
  std::int64_t totalBytes() const;
  // A name for a new recording that no folder has yet ("20240611-153012", then "-2", ...).
  std::string newId() const;
  // Letters, digits, '-', '_' and '.', not starting with '.': a folder name, never a path.
  static bool validId(const std::string& id);
  // The listing entry of one finished (or abandoned) recording folder.
  static RecordingInfo describe(const std::string& folder);

  enum class Removal { Removed, NotFound, Failed };
  Removal remove(const std::string& id, std::string& why) const;

 private:
  std::string dir_;
};

}  // namespace vergence::record

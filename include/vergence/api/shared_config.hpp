// The effective configuration while running: read by GET /api/config, replaced by a validated
// PATCH. A copy is handed out under a short lock; nobody holds a reference across requests.
#pragma once

#include <mutex>

#include "vergence/config/config.hpp"

namespace vergence::api {

class SharedConfig {
 public:
  explicit SharedConfig(Config config) : config_(std::move(config)) {}
  Config get() const {
    std::lock_guard lock(mutex_);
    return config_;
  }
  void set(Config config) {
    std::lock_guard lock(mutex_);
    config_ = std::move(config);
  }
  // Serialises read-modify-write (PATCH) so two patches never lose one another.
  std::mutex& patchMutex() { return patch_mutex_; }

 private:
  mutable std::mutex mutex_;
  std::mutex patch_mutex_;
  Config config_;
};

}  // namespace vergence::api

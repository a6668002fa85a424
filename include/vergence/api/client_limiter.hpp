// Caps the long-lived connections (MJPEG streams, event streams): each holds one HTTP pool
// thread for its whole life, so beyond the cap a request answers 503 instead of queueing.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>

namespace vergence::api {

class ClientLimiter {
 public:
  explicit ClientLimiter(int limit) : limit_(limit) {}

  // A lease while the client is connected (released when the last copy goes), or null when full.
  using Lease = std::shared_ptr<void>;
  Lease tryAcquire();

  int active() const { return active_.load(); }
  int limit() const { return limit_; }
  std::uint64_t refused() const { return refused_.load(); }
  std::uint64_t served() const { return served_.load(); }

 private:
  const int limit_;
  std::atomic<int> active_{0};
  std::atomic<std::uint64_t> refused_{0};
  std::atomic<std::uint64_t> served_{0};
};

}  // namespace vergence::api

// What the HTTP server counts for /metrics and /api/health: requests answered by status code
// (counted before the answer is written, so a client that has its answer sees it counted),
// handler failures with the last one's context, and connections refused for a full queue.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>

namespace vergence::api {

class RequestCounters {
 public:
  void count(int status);
  // Status code -> requests answered with it (codes 100..599).
  std::map<int, std::uint64_t> snapshot() const;

  // A handler, content provider or worker threw; `context` says which (method, route, what).
  void handlerFailed(const std::string& context);
  std::uint64_t handlerFailures() const { return handler_failures_.load(); }
  std::string lastFailure() const;

  // A connection answered 503 at once because every worker was busy and the queue was full.
  void refusedBusy() { refused_busy_.fetch_add(1); }
  std::uint64_t refusedBusyCount() const { return refused_busy_.load(); }

  // A change refused with 429 (rate limit) or by the access rules (401/403/415).
  void rateLimited() { rate_limited_.fetch_add(1); }
  std::uint64_t rateLimitedCount() const { return rate_limited_.load(); }
  void accessRefused() { access_refused_.fetch_add(1); }
  std::uint64_t accessRefusedCount() const { return access_refused_.load(); }

  // The worker pool as it is now (set by the pool whenever it changes).
  void setPool(std::size_t busy, std::size_t queued) {
    pool_busy_.store(busy);
    pool_queued_.store(queued);
  }
  std::size_t poolBusy() const { return pool_busy_.load(); }
  std::size_t poolQueued() const { return pool_queued_.load(); }

 private:
  std::array<std::atomic<std::uint64_t>, 500> by_status_{};
  std::atomic<std::uint64_t> handler_failures_{0};
  std::atomic<std::uint64_t> refused_busy_{0};
  std::atomic<std::uint64_t> rate_limited_{0};
  std::atomic<std::uint64_t> access_refused_{0};
  std::atomic<std::size_t> pool_busy_{0};
  std::atomic<std::size_t> pool_queued_{0};
  mutable std::mutex last_failure_mutex_;
  std::string last_failure_;
};

}  // namespace vergence::api

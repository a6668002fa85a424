// The HTTP server's worker threads: a fixed pool sized for the capped long-lived streams, run
// at a lower scheduling priority than the control loop, so that however many clients watch, the
// loop gets the CPU first (the loop never waits for a client; this keeps it from being starved).
// The queue of accepted connections waiting for a worker is bounded: beyond it a connection is
// handed to a refusal thread, which answers 503 JSON at once instead of letting it wait for ever.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include <httplib.h>

#include "vergence/api/request_counters.hpp"

namespace vergence::api {

inline constexpr int kHttpNiceness = 5;  // added to the process's nice value, per worker thread
inline constexpr std::size_t kMaxPendingRefusals = 256;  // beyond: refused on the accepting thread

struct HttpPoolStats {
  std::size_t threads = 0;
  std::size_t busy = 0;      // workers running a connection now
  std::size_t queued = 0;    // connections waiting for a worker
  std::size_t max_queued = 0;
  std::uint64_t refused = 0; // connections answered 503 because the queue was full
};

class HttpThreadPool final : public httplib::TaskQueue {
 public:
  // `max_queued` connections may wait for a worker; failures of jobs are counted in `counters`.
  // `on_destroy` runs first in the destructor (the owner forgets its pointer under its own lock).
  HttpThreadPool(std::size_t threads, std::size_t max_queued, RequestCounters* counters = nullptr,
                 std::function<void()> on_destroy = {});
  ~HttpThreadPool() override;

  // Called by httplib's accepting thread with one connection's job. A job beyond the queue bound
  // still runs, on the refusal thread, where refusing() is true: it answers 503 and closes.
  void enqueue(std::function<void()> job) override;
  void shutdown() override;  // runs the queued jobs to the end, then joins

  HttpPoolStats stats() const;
  // True while a refused job runs: the connection is to be answered 503 and closed, quickly.
  static bool refusing();

 private:
  void work();
  void refuseLoop();
  void runRefusal(std::function<void()>& job);
  void publishLocked();  // the pool's state into the counters (under mutex_)

  const std::size_t max_queued_;
  RequestCounters* counters_;
  std::function<void()> on_destroy_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> jobs_;
  std::deque<std::function<void()>> refusals_;
  std::condition_variable wake_refuser_;
  bool stopping_ = false;
  std::atomic<std::size_t> busy_{0};
  std::atomic<std::uint64_t> refused_{0};
  std::vector<std::jthread> workers_;
  std::jthread refuser_;
};

// Answers a connection that no worker can take: reads its request head (briefly, so the answer
// is not lost to a reset), writes 503 JSON with Retry-After and closes the socket.
void answerBusyAndClose(int fd, std::size_t max_queued);

}  // namespace vergence::api

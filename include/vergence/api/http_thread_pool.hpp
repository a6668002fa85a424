// The HTTP server's worker threads: a fixed pool sized for the capped long-lived streams, run
// at a lower scheduling priority than the control loop, so that however many clients watch, the
// loop gets the CPU first (the loop never waits for a client; this keeps it from being starved).
#pragma once

#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include <httplib.h>

namespace vergence::api {

inline constexpr int kHttpNiceness = 5;  // added to the process's nice value, per worker thread

class HttpThreadPool final : public httplib::TaskQueue {
 public:
  explicit HttpThreadPool(std::size_t threads);
  ~HttpThreadPool() override;

  void enqueue(std::function<void()> job) override;
  void shutdown() override;  // runs the queued jobs to the end, then joins

 private:
  void work();

  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> jobs_;
  bool stopping_ = false;
  std::vector<std::jthread> workers_;
};

}  // namespace vergence::api

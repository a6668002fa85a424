// Worker pool for cpp-httplib: lowered thread priority, a bounded queue, a refusal thread.
#include "vergence/api/http_thread_pool.hpp"

#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cstring>
#include <string>

#include "vergence/api/handler_guard.hpp"
#include "vergence/api/http_json.hpp"

namespace vergence::api {
namespace {

thread_local bool t_refusing = false;

void lowerPriority() {
  // On Linux the nice value belongs to the thread; only this worker is lowered, not the loop.
  // Failure (a sandbox refusing it) leaves the default priority, which is still correct.
  const int current = getpriority(PRIO_PROCESS, static_cast<id_t>(gettid()));
  (void)setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), current + kHttpNiceness);
}

}  // namespace

HttpThreadPool::HttpThreadPool(std::size_t threads, std::size_t max_queued, RequestCounters* counters,
                               std::function<void()> on_destroy)
    : max_queued_(max_queued), counters_(counters), on_destroy_(std::move(on_destroy)) {
  workers_.reserve(threads);
  for (std::size_t i = 0; i < threads; ++i) workers_.emplace_back([this] { work(); });
  refuser_ = std::jthread([this] { refuseLoop(); });
}

HttpThreadPool::~HttpThreadPool() {
  if (on_destroy_) on_destroy_();
  shutdown();
}

void HttpThreadPool::enqueue(std::function<void()> job) {
  {
    std::lock_guard lock(mutex_);
    // Jobs beyond the idle workers wait; at most max_queued_ of them.
    const std::size_t idle = workers_.size() - std::min(workers_.size(), busy_.load());
    if (jobs_.size() < idle + max_queued_) {
      jobs_.push_back(std::move(job));
      publishLocked();
      wake_.notify_one();
      return;
    }
    refused_.fetch_add(1);
    if (refusals_.size() < kMaxPendingRefusals) {
      refusals_.push_back(std::move(job));
      wake_refuser_.notify_one();
      return;
    }
  }
  // A flood beyond even the refusal queue: refuse here, which slows the accepting down.
  runRefusal(job);
}

void HttpThreadPool::shutdown() {
  {
    std::lock_guard lock(mutex_);
    if (stopping_ && workers_.empty()) return;
    stopping_ = true;
  }
  wake_.notify_all();
  wake_refuser_.notify_all();
  workers_.clear();  // joins
  if (refuser_.joinable()) refuser_.join();
}

HttpPoolStats HttpThreadPool::stats() const {
  std::lock_guard lock(mutex_);
  return {workers_.size(), busy_.load(), jobs_.size(), max_queued_, refused_.load()};
}

bool HttpThreadPool::refusing() { return t_refusing; }

void HttpThreadPool::publishLocked() {
  if (counters_ != nullptr) counters_->setPool(busy_.load(), jobs_.size());
}

void HttpThreadPool::work() {
  lowerPriority();
  for (;;) {
    std::function<void()> job;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [this] { return stopping_ || !jobs_.empty(); });
      if (jobs_.empty()) return;  // stopping and nothing left
      job = std::move(jobs_.front());
      jobs_.pop_front();
      busy_.fetch_add(1);
      publishLocked();
    }
    // The last barrier: nothing thrown by a connection's job ends the process.
    runGuarded(counters_, "http worker", job);
    std::lock_guard lock(mutex_);
    busy_.fetch_sub(1);
    publishLocked();
  }
}

void HttpThreadPool::refuseLoop() {
  for (;;) {
    std::function<void()> job;
    {
      std::unique_lock lock(mutex_);
      wake_refuser_.wait(lock, [this] { return stopping_ || !refusals_.empty(); });
      if (refusals_.empty()) return;
      job = std::move(refusals_.front());
      refusals_.pop_front();
    }
    runRefusal(job);
  }
}

void HttpThreadPool::runRefusal(std::function<void()>& job) {
  const bool before = t_refusing;
  t_refusing = true;
  runGuarded(counters_, "http refusal", job);
  t_refusing = before;
  if (counters_ != nullptr) {
    counters_->refusedBusy();
    counters_->count(503);
  }
}

void answerBusyAndClose(int fd, std::size_t max_queued) {
  // Short timeouts: this runs on the refusal thread (or the accepting one) and must not linger.
  timeval brief{0, 200'000};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &brief, sizeof brief);
  ::setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &brief, sizeof brief);
  std::string head;
  char buffer[2048];
  while (head.size() < 16 * 1024 && head.find("\r\n\r\n") == std::string::npos) {
    const ssize_t n = ::recv(fd, buffer, sizeof buffer, 0);
    if (n <= 0) break;
    head.append(buffer, static_cast<std::size_t>(n));
  }
  const std::string body = jsonText({{"error", "server busy"},
                                     {"detail", "every HTTP worker is busy and " + std::to_string(max_queued) +
                                                    " connections are waiting already; try again shortly"}});
  const std::string answer = "HTTP/1.1 503 Service Unavailable\r\nContent-Type: application/json\r\n"
                             "Content-Length: " + std::to_string(body.size()) +
                             "\r\nRetry-After: 1\r\nCache-Control: no-store\r\nConnection: close\r\n\r\n" + body;
  std::size_t sent = 0;
  while (sent < answer.size()) {
    const ssize_t n = ::send(fd, answer.data() + sent, answer.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) break;
    sent += static_cast<std::size_t>(n);
  }
  ::shutdown(fd, SHUT_WR);
  ::close(fd);
}

}  // namespace vergence::api

// The top level of every thread the server starts (the loop, camera readers, the servo writer,
// the simulated cameras, detection tasks): a failure that escapes the thread's work is caught,
// logged with the thread's name and counted, and the thread goes on (a reader reopens, the loop
// stops the head and restarts) instead of reaching std::terminate.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <stop_token>
#include <string>

namespace vergence::rig {

struct FailureRecord {
  std::uint64_t count = 0;
  std::string last;        // "<thread>: <what>" of the newest failure
  double last_age_s = -1;  // seconds since it (steady clock); -1 before the first
};

// The failures of one thread: counted, the newest kept, each logged to stderr once.
class FailureLog {
 public:
  explicit FailureLog(std::string thread_name);
  // Logs "vergence: <thread> failed: <what>" and counts it; never throws.
  void record(const std::string& what) noexcept;
  FailureRecord snapshot() const;
  const std::string& threadName() const { return name_; }

 private:
  std::string name_;
  mutable std::mutex mutex_;
  FailureRecord record_;
  std::chrono::steady_clock::time_point last_time_{};
};

// Inside a catch block: what the exception in flight says (std::exception::what, or a note
// that it was something else).
std::string describeCurrentException();

// Runs `body`; when it throws, records the failure in `failures` and returns its text.
// Never throws.
std::optional<std::string> runGuarded(FailureLog& failures, const std::function<void()>& body);

struct RestartPolicy {
  double initial_backoff_s = 0.5;
  double max_backoff_s = 10.0;    // doubling up to this
  double healthy_after_s = 30.0;  // a body that ran this long before failing starts over at
                                  // the initial backoff
};

// A thread's whole life: runs body(stop) until it returns or `stop` is requested. When the
// body throws, the failure is recorded, on_failure(what) runs (itself guarded), and after a
// backoff (cut short by `stop`) the body runs again.
void runRestarting(std::stop_token stop, FailureLog& failures, const RestartPolicy& policy,
                   const std::function<void(std::stop_token)>& body,
                   const std::function<void(const std::string&)>& on_failure);

}  // namespace vergence::rig

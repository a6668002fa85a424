// Catch, log, count and restart at the top of every thread (see thread_guard.hpp).
#include "vergence/rig/thread_guard.hpp"

#include <algorithm>
#include <condition_variable>
#include <exception>
#include <string>

#include "vergence/log/log.hpp"

namespace vergence::rig {

FailureLog::FailureLog(std::string thread_name) : name_(std::move(thread_name)) {}

void FailureLog::record(const std::string& what) noexcept {
  try {
    std::lock_guard lock(mutex_);
    ++record_.count;
    record_.last = name_ + ": " + what;
    last_time_ = std::chrono::steady_clock::now();
    // One line per failure, with the thread and the count, so a log tells a one-off from a
    // failure that repeats at every restart.
    log::error(name_, "failed (" + std::to_string(record_.count) + "): " + what);
  } catch (...) {
    // Out of memory while logging: nothing more can be said, and it must not escape.
  }
}

FailureRecord FailureLog::snapshot() const {
  std::lock_guard lock(mutex_);
  FailureRecord record = record_;
  if (record.count > 0) {
    record.last_age_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - last_time_).count();
  }
  return record;
}

std::string describeCurrentException() {
  try {
    throw;
  } catch (const std::exception& e) {
    return e.what();
  } catch (...) {
    return "an exception that is not a std::exception";
  }
}

std::optional<std::string> runGuarded(FailureLog& failures, const std::function<void()>& body) {
  try {
    body();
    return std::nullopt;
  } catch (...) {
    std::string what;
    try {
      what = describeCurrentException();
    } catch (...) {
      what = "unknown failure";
    }
    failures.record(what);
    return what;
  }
}

void runRestarting(std::stop_token stop, FailureLog& failures, const RestartPolicy& policy,
                   const std::function<void(std::stop_token)>& body,
                   const std::function<void(const std::string&)>& on_failure) {
  double backoff = policy.initial_backoff_s;
  std::mutex mutex;
  std::condition_variable_any wake;
  while (!stop.stop_requested()) {
    const auto started = std::chrono::steady_clock::now();
    const auto failure = runGuarded(failures, [&] { body(stop); });
    if (!failure) return;  // the body finished: a stop, or nothing left to do
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count() >=
        policy.healthy_after_s) {
      backoff = policy.initial_backoff_s;
    }
    // What to do about it (stop the head, mark a source down) must not end the thread either.
    runGuarded(failures, [&] { on_failure(*failure); });
    std::unique_lock lock(mutex);
    wake.wait_for(lock, stop, std::chrono::duration<double>(backoff), [] { return false; });
    backoff = std::min(backoff * 2, policy.max_backoff_s);
  }
}

}  // namespace vergence::rig

// The long-lived helper thread (helper_thread.hpp).
#include "vergence/rig/helper_thread.hpp"

#include <stdexcept>
#include <utility>

namespace vergence::rig {

HelperThread::HelperThread() : thread_([this](std::stop_token stop) { run(stop); }) {}

HelperThread::~HelperThread() {
  waitQuietly();
  thread_.request_stop();  // wakes the wait in run() through the stop token
}

void HelperThread::start(std::function<void()> job) {
  if (!job) throw std::invalid_argument("helper thread: empty job");
  std::lock_guard lock(mutex_);
  if (busy_) throw std::logic_error("helper thread: a job is still running; wait() for it first");
  job_ = std::move(job);
  busy_ = true;
  error_ = nullptr;
  changed_.notify_all();
}

void HelperThread::wait() {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [this] { return !busy_; });
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
}

void HelperThread::waitQuietly() noexcept {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [this] { return !busy_; });
  error_ = nullptr;
}

void HelperThread::run(std::stop_token stop) {
  std::unique_lock lock(mutex_);
  while (changed_.wait(lock, stop, [this] { return bool(job_); })) {
    std::function<void()> job = std::exchange(job_, nullptr);
    lock.unlock();
    std::exception_ptr error;
    try {
      job();
    } catch (...) {
      error = std::current_exception();
    }
    job = nullptr;  // what it holds goes before the owner hears it is done
    lock.lock();
    error_ = error;
    busy_ = false;
    changed_.notify_all();
  }
}

}  // namespace vergence::rig

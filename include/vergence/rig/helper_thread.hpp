// One long-lived thread that runs a job while its owner does other work: the right eye's face
// search beside the left's, every frame.
//
// Not std::async, which starts a thread per call: OpenCV 4.6 keeps each thread's thread-local
// data (the buffers parallel_for_ and cvtColor set up, some 850 bytes) after the thread has
// ended, until the process does. At 30 frames a second that was 1.2 MB a minute of heap the
// idle server never gave back (measured with heaptrack; soak.py's heap slope failed on it).
#pragma once

#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

namespace vergence::rig {

class HelperThread {
 public:
  HelperThread();
  ~HelperThread();  // waits for a job still running, then ends the thread
  HelperThread(const HelperThread&) = delete;
  HelperThread& operator=(const HelperThread&) = delete;

  // Hands the job to the thread. One job at a time: wait() for it before the next start().
  void start(std::function<void()> job);
  // Blocks until the job last started has finished; rethrows what it threw.
  void wait();
  // The same, for an owner that is already unwinding: what the job threw is dropped.
  void waitQuietly() noexcept;

 private:
  void run(std::stop_token stop);

  std::mutex mutex_;
  std::condition_variable_any changed_;
  std::function<void()> job_;  // handed over, not yet taken by the thread
  bool busy_ = false;          // from start() until the job has finished
  std::exception_ptr error_;
  std::jthread thread_;  // last: it uses everything above
};

}  // namespace vergence::rig

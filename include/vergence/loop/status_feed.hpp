// Every cycle's status, in order, for readers that must not miss one (an experiment watching
// the live loop): the loop thread publishes into each subscriber's bounded queue and never
// waits; a subscriber that falls behind loses its oldest entries and is told how many.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "vergence/loop/loop_status.hpp"

namespace vergence::loop {

// The status after one stereo frame was handled, and when that frame was exposed (rig clock).
struct StatusFrame {
  LoopStatus status;
  double exposure_s = 0;
};

// One reader's queue. Any thread may read it; the loop thread fills it.
class StatusSubscription {
 public:
  explicit StatusSubscription(std::size_t capacity);

  // The oldest unread entry, waiting up to `timeout_s` for one; nullopt on timeout or close.
  std::optional<StatusFrame> next(double timeout_s);
  std::optional<StatusFrame> tryNext();
  // Entries lost because the queue was full.
  std::uint64_t dropped() const;
  // Wakes a waiting reader for good (the reader is being stopped).
  void close();

  void push(const StatusFrame& frame);  // the loop thread's side

 private:
  const std::size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<StatusFrame> queue_;
  std::uint64_t dropped_ = 0;
  bool closed_ = false;
};

class StatusFeed {
 public:
  // The subscription lives as long as the caller holds it; the feed only keeps a weak pointer.
  std::shared_ptr<StatusSubscription> subscribe(std::size_t capacity);
  bool hasSubscribers() const;
  void publish(const StatusFrame& frame);

 private:
  mutable std::mutex mutex_;
  std::vector<std::weak_ptr<StatusSubscription>> subscribers_;
};

}  // namespace vergence::loop

// Bounded per-reader queues of the loop's statuses.
#include "vergence/loop/status_feed.hpp"

#include <algorithm>
#include <chrono>

namespace vergence::loop {

StatusSubscription::StatusSubscription(std::size_t capacity)
    : capacity_(std::max<std::size_t>(1, capacity)) {}

std::optional<StatusFrame> StatusSubscription::next(double timeout_s) {
  std::unique_lock lock(mutex_);
  const auto timeout = std::chrono::duration<double>(std::max(0.0, timeout_s));
  ready_.wait_for(lock, timeout, [&] { return closed_ || !queue_.empty(); });
  if (queue_.empty()) return std::nullopt;
  StatusFrame frame = std::move(queue_.front());
  queue_.pop_front();
  return frame;
}

std::optional<StatusFrame> StatusSubscription::tryNext() {
  return next(0);
}

std::uint64_t StatusSubscription::dropped() const {
  std::lock_guard lock(mutex_);
  return dropped_;
}

void StatusSubscription::close() {
  {
    std::lock_guard lock(mutex_);
    closed_ = true;
  }
  ready_.notify_all();
}

void StatusSubscription::push(const StatusFrame& frame) {
  {
    std::lock_guard lock(mutex_);
    if (closed_) return;
    if (queue_.size() >= capacity_) {
      queue_.pop_front();
      ++dropped_;
    }
    queue_.push_back(frame);
  }
  ready_.notify_one();
}

std::shared_ptr<StatusSubscription> StatusFeed::subscribe(std::size_t capacity) {
  auto subscription = std::make_shared<StatusSubscription>(capacity);
  std::lock_guard lock(mutex_);
  subscribers_.push_back(subscription);
  return subscription;
}

bool StatusFeed::hasSubscribers() const {
  std::lock_guard lock(mutex_);
  return std::any_of(subscribers_.begin(), subscribers_.end(),
                     [](const auto& s) { return !s.expired(); });
}

void StatusFeed::publish(const StatusFrame& frame) {
  std::vector<std::shared_ptr<StatusSubscription>> live;
  {
    std::lock_guard lock(mutex_);
    std::erase_if(subscribers_, [](const auto& s) { return s.expired(); });
    for (const auto& weak : subscribers_) {
      if (auto s = weak.lock()) live.push_back(std::move(s));
    }
  }
  // Outside the feed's lock: a subscriber's own lock is short, but never nested.
  for (const auto& s : live) s->push(frame);
}

}  // namespace vergence::loop

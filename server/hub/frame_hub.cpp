// Newest-frame-wins hand-over between the control loop and the HTTP readers.
#include "vergence/hub/frame_hub.hpp"

#include <chrono>
#include <utility>

namespace vergence::hub {

void FrameHub::publish(const rig::StereoFrame& frame, const loop::Annotations& annotations) {
  std::shared_ptr<const HubFrame> previous;
  {
    std::lock_guard lock(mutex_);
    ++sequence_;
    auto next = std::make_shared<const HubFrame>(sequence_, frame, annotations, &encodes_);
    // The old frame is released outside the lock so its JPEGs are not freed while holding it.
    previous = std::exchange(latest_, std::move(next));
  }
  changed_.notify_all();
}

std::shared_ptr<const HubFrame> FrameHub::latest() const {
  std::lock_guard lock(mutex_);
  return latest_;
}

std::shared_ptr<const HubFrame> FrameHub::waitNewer(std::uint64_t after, double timeout_s) const {
  std::unique_lock lock(mutex_);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  const bool ready = changed_.wait_until(lock, deadline, [&] {
    return closed_ || (latest_ && latest_->sequence() > after);
  });
  if (!ready || closed_) return nullptr;
  return latest_;
}

void FrameHub::close() {
  {
    std::lock_guard lock(mutex_);
    closed_ = true;
  }
  changed_.notify_all();
}

bool FrameHub::closed() const {
  std::lock_guard lock(mutex_);
  return closed_;
}

HubStats FrameHub::stats() const {
  std::lock_guard lock(mutex_);
  return {sequence_, encodes_.load()};
}

}  // namespace vergence::hub

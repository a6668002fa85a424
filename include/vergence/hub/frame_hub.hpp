// The newest stereo frame for every reader (streams, snapshots, events): the loop publishes,
// newest wins, readers wait on a sequence number. mjpg-streamer's idea, without its globals.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>

#include "vergence/hub/hub_frame.hpp"
#include "vergence/loop/frame_sink.hpp"

namespace vergence::hub {

struct HubStats {
  std::uint64_t published = 0;  // frames the loop handed over
  std::uint64_t encodes = 0;    // JPEGs made (one per frame and option set actually asked for)
};

class FrameHub final : public loop::FrameSink {
 public:
  // Swaps the newest frame under a short lock and wakes the waiters; never encodes or blocks.
  void publish(const rig::StereoFrame& frame, const loop::Annotations& annotations) override;

  // The newest frame, or null before the first.
  std::shared_ptr<const HubFrame> latest() const;
  // The newest frame with a sequence above `after`; null after `timeout_s` or once closed.
  std::shared_ptr<const HubFrame> waitNewer(std::uint64_t after, double timeout_s) const;

  // Wakes every waiter for good (server stopping); later waits return null at once.
  void close();
  bool closed() const;

  HubStats stats() const;

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  std::shared_ptr<const HubFrame> latest_;
  std::uint64_t sequence_ = 0;
  bool closed_ = false;
  std::atomic<std::uint64_t> encodes_{0};
};

}  // namespace vergence::hub

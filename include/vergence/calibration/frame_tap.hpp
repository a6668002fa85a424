// The frames the loop takes, one per cycle, for the calibration procedures that watch the
// image (rotation, timing): waits for the loop's thread in the server, steps the loop in tools
// and tests. Frames come from the hub the loop publishes to, with their timestamps.
#pragma once

#include <memory>

#include "vergence/hub/frame_hub.hpp"
#include "vergence/loop/control_loop.hpp"

namespace vergence::calibration {

class FrameTap {
 public:
  FrameTap(loop::ControlLoop& loop, const hub::FrameHub& hub) : loop_(loop), hub_(hub) {}

  // The frame of the next cycle; null after `timeout_s` without one.
  std::shared_ptr<const hub::HubFrame> next(double timeout_s = 1.0) {
    const std::uint64_t before = loop_.cycles();
    if (!loop_.nextCycle(before, timeout_s)) return nullptr;
    return hub_.latest();
  }
  loop::ControlLoop& loop() { return loop_; }

 private:
  loop::ControlLoop& loop_;
  const hub::FrameHub& hub_;
};

}  // namespace vergence::calibration

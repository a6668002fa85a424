// The frame period and command cycle a pursuit aims by.
#include "vergence/control/command_rhythm.hpp"

#include <algorithm>
#include <cmath>

namespace vergence::control {

namespace {
// Intervals shorter than this are one frame stamped twice (a jittery clock), not a period.
constexpr double kShortestPeriodS = 0.001;
// A frame exposed exactly as a command takes effect still shows the gaze before it (the frame
// a command is sent on shows the old one): rounding must not decide that.
constexpr double kEdgeS = 1e-6;
}  // namespace

void CommandRhythm::reset() { *this = CommandRhythm(); }

void CommandRhythm::observe(double exposure_s) {
  if (last_exposure_s_) {
    const double interval = exposure_s - *last_exposure_s_;
    if (interval >= kShortestPeriodS) {
      frame_period_s_ = std::min(frame_period_s_.value_or(interval), interval);
      if (last_commanded_) {
        cycle_s_ = cycle_s_ ? (1 - kCycleWeight) * *cycle_s_ + kCycleWeight * interval : interval;
      }
    }
  }
  last_exposure_s_ = exposure_s;
  last_commanded_ = false;
}

void CommandRhythm::limitCycle(double longest_s) {
  // The frame handed over next is a whole number of periods on, at least one: a wait shorter
  // than a period still lasts until the next frame (frames measured while moving, a cycle of
  // one frame, are left as they are).
  double longest = std::max(0.0, longest_s);
  if (frame_period_s_) longest = *frame_period_s_ * std::max(1.0, std::ceil(longest / *frame_period_s_ - kEdgeS));
  if (cycle_s_ && *cycle_s_ > longest) cycle_s_ = longest;
}

double CommandRhythm::aimDelayS(double effect_delay_s, double fallback_cycle_s) const {
  const double delay = std::max(0.0, effect_delay_s);
  const double cycle = std::max(0.0, cycle_s_.value_or(fallback_cycle_s));
  if (!frame_period_s_) return delay + cycle / 2;  // frames at any moment: the hold's middle
  // Frames come every period after the one in hand: the first that sees the gaze is the first
  // exposed after it takes effect, the last is the last exposed before the next one does.
  const double period = *frame_period_s_;
  const double first = std::floor((delay + kEdgeS) / period) + 1;
  const double last = std::max(first, std::floor((cycle + delay + kEdgeS) / period));
  return period * (first + last) / 2;
}

}  // namespace vergence::control

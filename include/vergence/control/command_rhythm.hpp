// When a gaze commanded on a frame will be seen: a command takes effect a while after the
// frame was exposed (the camera's latency, the controller's time, the horns' travel) and holds
// until the next command takes effect, which is one of the loop's cycles later (the frames it
// skips while the horns settle). Aiming at where the target will be at the middle of the
// frames that see the gaze, rather than where it was seen, halves a pursuit's lag and centres
// the rest on zero. The camera's frame period and the cycle are learnt from the frames the
// controller is handed, so frames measured while moving (a shorter cycle) need no change here.
#pragma once

#include <optional>

namespace vergence::control {

class CommandRhythm {
 public:
  // Weight of the newest cycle in the running mean (a few cycles' memory).
  static constexpr double kCycleWeight = 0.3;

  void reset();
  // A frame exposed at `exposure_s` reached the controller.
  void observe(double exposure_s);
  // The frame observed last led to a command: the interval to the next one is a cycle.
  void commanded() { last_commanded_ = true; }
  // The cycle learnt so far is at most `longest_s` from now on, rounded up to whole frame
  // periods (commands of another kind are to come, which the loop waits out for no longer than
  // that). The frame period stays.
  void limitCycle(double longest_s);

  // The camera's frame period (the shortest interval between frames handed over); nullopt
  // before two consecutive frames were seen.
  std::optional<double> framePeriodS() const { return frame_period_s_; }
  // From a commanding frame's exposure to the next frame handed over; nullopt before one.
  std::optional<double> cycleS() const { return cycle_s_; }

  // Seconds after the frame's exposure at which to aim a command that takes effect
  // `effect_delay_s` after it: the mean exposure time of the frames that will see it, from
  // the first exposed after it takes effect to the last before the next command does.
  // `fallback_cycle_s` stands in for the cycle until one was seen.
  double aimDelayS(double effect_delay_s, double fallback_cycle_s) const;

 private:
  std::optional<double> last_exposure_s_;
  bool last_commanded_ = false;
  std::optional<double> frame_period_s_;
  std::optional<double> cycle_s_;
};

}  // namespace vergence::control

// Procedure 4, timing: an eye is stepped while its camera watches a still room, and the first
// frame that shows the move tells how late that camera's timestamps are (beyond the servo's
// dead time). Repeated, each trial bounds the error between two frames; together they pin it
// to a fraction of a frame when the steps fall at different phases of the frame clock.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "vergence/calibration/frame_tap.hpp"
#include "vergence/calibration/rotation_check.hpp"

namespace vergence::calibration {

// One trial: the error of the camera's stamps lies in (low, high] seconds (late is positive).
struct TimingBound {
  double low_s = 0, high_s = 0;
};

struct EyeTiming {
  std::vector<TimingBound> trials;
  std::optional<double> error_s;        // how late the stamps are; add it to the latency
  double uncertainty_s = 0;
  double latency_before_s = 0;          // the latency the camera applied while measuring
  std::optional<double> latency_s;      // latency_before_s + error_s: what to apply
};

struct TimingOptions {
  int trials = 6;             // per eye
  double step_deg = 3;
  double dead_time_s = 0.005; // the Maestro's next 10 ms update, on average, and the servo's start
  double motion_px = 1.0;     // a frame this far from the one before the step has moved
  double wait_s = 1.0;        // for the move to show at all
  // Each eye's step in the direction its pulse rises (the joint's `direction`): the planner
  // takes an eye to a lower pulse in two commands (it arrives from below), and the step would
  // then be timed from the second of them.
  std::array<int, 2> pulse_up_sign{1, 1};
};

// The intersection of a camera's trial bounds (or, when noise makes them disagree, the
// median of their middles, to half a frame).
void combineBounds(EyeTiming& timing, double frame_period_s);

// Steps each eye in manual mode (restored afterwards). `latency_now_s`: the latency each
// camera applies to its stamps now (from its status). Throws std::runtime_error without frames.
std::array<EyeTiming, 2> measureTiming(FrameTap& tap, const std::array<double, 2>& latency_now_s,
                                       const TimingOptions& options = {}, const Progress& progress = {});

nlohmann::json toJson(const std::array<EyeTiming, 2>& timing);

}  // namespace vergence::calibration

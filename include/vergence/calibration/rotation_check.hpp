// Procedure 3, self-calibration by rotation (no target at all): each joint is stepped by a
// known amount while both cameras watch the room, and the image shift tells, per eye and
// joint, the pixels per degree and the sign. With the scales from the known distances that
// gives each lens's fx. The first-day faults (a joint wired the wrong way round, two servo
// channels or the two cameras swapped, a servo that does not move) are reported in words.
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "vergence/calibration/frame_tap.hpp"
#include "vergence/calibration/image_shift.hpp"
#include "vergence/control/control_context.hpp"

namespace vergence::calibration {

struct JointStep {
  Joint joint = Joint::Pan;
  double step_deg = 0;                  // nominal degrees commanded
  std::array<ImageShift, 2> shift{};    // per eye, the step there
  std::array<ImageShift, 2> back{};     // per eye, the step back
};

struct RotationMeasurements {
  std::vector<JointStep> steps;
  ImageShift stereo;  // the right image against the left at the start: the sign of disparity
};

struct RotationReport {
  std::vector<std::string> faults;            // plain words, each naming what to change
  std::array<std::optional<double>, 2> fx;    // per eye, from its own joint and its scale
  std::array<double, 2> px_per_deg{};         // per eye, own joint, per commanded degree
  bool ok() const { return faults.empty(); }
};

// What the shifts say, for the joints as `context` describes them (directions, channels,
// calibrated scales, the cameras' fx for what to expect). Pure.
RotationReport analyseRotation(const RotationMeasurements& m, const control::ControlContext& context);

struct RotationOptions {
  double eye_step_deg = 4;
  double pan_step_deg = 4;
  double tilt_step_deg = 3;
  double wait_s = 4;  // for the image to start moving and to come to rest again, each
};

using Progress = std::function<void(double fraction, const std::string& what)>;

// Steps every joint in manual mode (the mode is restored afterwards) and measures. Throws
// std::runtime_error when the cameras give no frames.
RotationMeasurements measureRotation(FrameTap& tap, const RotationOptions& options = {},
                                     const Progress& progress = {});

nlohmann::json toJson(const RotationMeasurements& m, const RotationReport& r);

}  // namespace vergence::calibration

// Where the head was when a frame was exposed, and how sure that is. The frame's exposure
// estimate (a driver's or the simulator's stamp, or only its arrival) and its uncertainty are
// laid against the settle model's history of moves: a frame is at rest when no joint can have
// moved at any time it may have been exposed; otherwise it is placed on the joints' modelled
// positions, uncertain by half of what they travel within that time (plus the model's own
// jitter). Whatever the clock says, a frame whose timing is uncertain is never taken as still.
// The model is only as good as the servos' configuration: its error on a head whose horns are
// slower than configured is carried separately, and both make the pose's sigma.
#pragma once

#include <array>

#include "vergence/control/control_context.hpp"
#include "vergence/control/settle_model.hpp"
#include "vergence/geometry/head_kinematics.hpp"

namespace vergence::loop {

// A horn this many times slower than its configuration says is still placed within the sigma.
inline constexpr double kSlowestServoFactor = 4.0;

struct FrameMotion {
  double exposure_s = 0;       // best estimate, rig clock
  double uncertainty_s = 0;    // the exposure lies within this either side
  std::array<double, 4> position_qus{};  // modelled horn positions at the exposure, by Joint
  std::array<double, 4> sigma_qus{};     // one-sigma position uncertainty, by Joint
  std::array<double, 4> speed_qus_s{};   // modelled speed at the exposure, by Joint
  // How far a horn kSlowestServoFactor times slower than modelled would lag behind the
  // modelled position at the exposure (the model's error, beyond the timing's), by Joint.
  std::array<double, 4> model_error_qus{};
  bool at_rest = false;        // no joint moved or settled at any time it may have been exposed
};

// The exposure of a stereo frame (the mean of both eyes' estimates) with an uncertainty that
// covers either eye's and their skew.
struct ExposureWindow {
  double exposure_s = 0;
  double uncertainty_s = 0;
};
ExposureWindow exposureOf(double left_s, double left_uncertainty_s, double right_s,
                          double right_uncertainty_s);

// `jitter_s`: how far the model's timing of the moves may be off, on top of the window.
FrameMotion frameMotion(const control::SettleModel& settle, const ExposureWindow& exposure,
                        double jitter_s = control::SettleModel::kTimingJitterS);

// Where the head looked from when the frame was exposed: the joints' physical angles through the
// calibrated mapping, each with a one-sigma (degrees) that adds the timing's spread, the model's
// error and a servo quantum. Zero sigma at rest: there the angles are the commanded ones.
struct ExposurePose {
  geometry::HeadAngles angles;
  std::array<double, 4> sigma_deg{};  // by Joint
  bool moving = false;
};
ExposurePose exposurePose(const control::ControlContext& context, const FrameMotion& motion);

}  // namespace vergence::loop

// Gradual vergence: proportional steps from the pixel offsets.
#include "vergence/control/gradual_controller.hpp"

#include <cmath>

namespace vergence::control {

GradualController::GradualController(const ControlContext& context)
    : context_(context), acquisition_(context) {}

void GradualController::setContext(const ControlContext& context) {
  context_ = context;
  acquisition_.setContext(context);
}

std::optional<ControlCommand> GradualController::step(const vision::StereoFaces& faces,
                                                      const HeadState& head) const {
  const double gain = context_.control.gradual_gain_qus_per_px;
  cv::Point2d left = faces.eyes[0]->centre - context_.camera(geometry::Eye::Left).centre();
  cv::Point2d right = faces.eyes[1]->centre - context_.camera(geometry::Eye::Right).centre();
  // A frame seen mid-move shows the offsets from where the eyes were then (exposure_angles); the
  // move under way still takes away what lies between there and the targets. The step is from
  // the targets, by the offsets that will be left: the step under way is not asked for twice,
  // and a small gain does not pull the targets back to where the eyes happened to be (a frame
  // at the via of a decisive move would otherwise undo its overshoot's return, every time).
  // The left eye's view turns with pan + left, the right eye's with pan - right; tilt moves both.
  constexpr double kRadPerDeg = M_PI / 180.0;
  const double left_px_per_deg = context_.camera(geometry::Eye::Left).fx() * kRadPerDeg;
  const double right_px_per_deg = context_.camera(geometry::Eye::Right).fx() * kRadPerDeg;
  const double tilt_px_per_deg = 0.5 *
                                 (context_.camera(geometry::Eye::Left).fy() +
                                  context_.camera(geometry::Eye::Right).fy()) *
                                 kRadPerDeg;
  const geometry::HeadAngles& to = head.angles;
  const geometry::HeadAngles& seen_from = head.exposure_angles;
  const double pan_to_come = to.pan_deg - seen_from.pan_deg;
  left.x -= (to.left_deg - seen_from.left_deg + pan_to_come) * left_px_per_deg;
  right.x += (to.right_deg - seen_from.right_deg - pan_to_come) * right_px_per_deg;
  left.y += (to.tilt_deg - seen_from.tilt_deg) * tilt_px_per_deg;
  right.y += (to.tilt_deg - seen_from.tilt_deg) * tilt_px_per_deg;
  const auto degrees = [&](Joint joint, double pixels) {
    return gain * pixels / context_.qusPerDegree(joint);
  };
  ControlCommand command;
  command.reason = "step";
  geometry::HeadAngles& a = command.angles;
  a = to;
  // A face right of centre: the left eye turns inward, the right eye outward (eq. 3.2).
  a.left_deg += degrees(Joint::Left, left.x);
  a.right_deg -= degrees(Joint::Right, right.x);
  // Face above centre (negative y) tilts up.
  a.tilt_deg -= degrees(Joint::Tilt, 0.5 * (left.y + right.y));
  // The neck takes part of the asymmetry and the eyes turn back by as much.
  const double pan = kPanShare * 0.5 * (to.left_deg - to.right_deg);
  const double pan_qus = std::abs(pan) * context_.qusPerDegree(Joint::Pan);
  if (pan_qus >= 1.0) {
    a.pan_deg += pan;
    a.left_deg -= pan;
    a.right_deg += pan;
  }
  // On target as the eyes will stand once the move under way is done (at rest: as they stand).
  const double vertical = 0.5 * (left.y + right.y);
  const bool on = std::max(std::hypot(left.x, vertical), std::hypot(right.x, vertical)) <=
                  context_.control.converge_tolerance_px;
  if (on && pan_qus < context_.servos.joint(Joint::Pan).deadband_qus) return std::nullopt;
  return command;
}

std::optional<ControlCommand> GradualController::update(const vision::StereoFaces& faces,
                                                        const HeadState& head) {
  if (!faces.both()) return acquisition_.update(faces, head);
  acquisition_.found();
  return step(faces, head);
}

}  // namespace vergence::control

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
  const cv::Point2d left = faces.eyes[0]->centre - context_.camera(geometry::Eye::Left).centre();
  const cv::Point2d right =
      faces.eyes[1]->centre - context_.camera(geometry::Eye::Right).centre();
  const auto degrees = [&](Joint joint, double pixels) {
    return gain * pixels / context_.qusPerDegree(joint);
  };
  ControlCommand command;
  command.reason = "step";
  geometry::HeadAngles& a = command.angles;
  a = head.angles;
  // A face right of centre: the left eye turns inward, the right eye outward (eq. 3.2).
  a.left_deg += degrees(Joint::Left, left.x);
  a.right_deg -= degrees(Joint::Right, right.x);
  // Face above centre (negative y) tilts up.
  a.tilt_deg -= degrees(Joint::Tilt, 0.5 * (left.y + right.y));
  // The neck takes part of the asymmetry and the eyes turn back by as much.
  const double pan = kPanShare * 0.5 * (head.angles.left_deg - head.angles.right_deg);
  const double pan_qus = std::abs(pan) * context_.qusPerDegree(Joint::Pan);
  if (pan_qus >= 1.0) {
    a.pan_deg += pan;
    a.left_deg -= pan;
    a.right_deg += pan;
  }
  const bool on = facesOnTarget(faces, context_.cameras, context_.control.converge_tolerance_px);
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

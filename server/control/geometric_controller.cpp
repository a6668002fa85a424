// Geometric vergence with triangulation and inverse kinematics.
#include "vergence/control/geometric_controller.hpp"

#include <cmath>

#include "vergence/control/aim.hpp"
#include "vergence/geometry/triangulation.hpp"
#include "vergence/geometry/vergence_step.hpp"

namespace vergence::control {

GeometricController::GeometricController(const ControlContext& context)
    : context_(context), acquisition_(context) {}

void GeometricController::setContext(const ControlContext& context) {
  context_ = context;
  acquisition_.setContext(context);
}

void GeometricController::reset() {
  acquisition_.reset();
  fixation_requested_ = false;
}

bool GeometricController::requestFixation() {
  fixation_requested_ = true;
  return true;
}

double GeometricController::eyeOffsetPx(const vision::FaceMeasurement& face) const {
  return cv::norm(face.centre - context_.camera.centre());
}

std::optional<ControlCommand> GeometricController::fixation(const vision::StereoFaces& faces,
                                                            const HeadState& head) const {
  const auto& left = *faces.eyes[0];
  const auto& right = *faces.eyes[1];
  ControlCommand command;
  command.fixation = true;
  command.reason = "fixate";
  const auto hit = geometry::triangulateRays(context_.head, head.angles,
                                             context_.camera.pixelToRay(left.centre),
                                             context_.camera.pixelToRay(right.centre));
  std::optional<geometry::HeadAngles> angles;
  if (hit) angles = aimAt(context_, hit->point_mm, head.angles, true);
  if (!angles) {
    // Rays that do not meet ahead (parallel, or a wrong pairing): each eye its own angle.
    angles = head.angles;
    angles->left_deg += geometry::vergenceCorrectionDeg(context_.camera, geometry::Eye::Left,
                                                        left.centre);
    angles->right_deg += geometry::vergenceCorrectionDeg(context_.camera, geometry::Eye::Right,
                                                         right.centre);
  }
  if (!context_.control.geometric_tilt || !hit) {
    // Tilt by the camera model's vertical angle of the mean face height (positive down).
    const cv::Point2d mean = 0.5 * (left.centre + right.centre);
    angles->tilt_deg = head.angles.tilt_deg -
                       context_.camera.verticalAngle(mean) * 180.0 / M_PI;
  }
  command.angles = *angles;
  const double tolerance = context_.control.converge_tolerance_px;
  command.policy[static_cast<int>(Joint::Pan)] = MovePolicy::HoldIfSmall;
  command.policy[static_cast<int>(Joint::Tilt)] = MovePolicy::HoldIfSmall;
  // An eye off target must get there even when the correction is below its deadband.
  command.policy[static_cast<int>(Joint::Left)] =
      eyeOffsetPx(left) > tolerance ? MovePolicy::Decisive : MovePolicy::HoldIfSmall;
  command.policy[static_cast<int>(Joint::Right)] =
      eyeOffsetPx(right) > tolerance ? MovePolicy::Decisive : MovePolicy::HoldIfSmall;
  return command;
}

std::optional<ControlCommand> GeometricController::update(const vision::StereoFaces& faces,
                                                          const HeadState& head) {
  const bool on_command = context_.control.geometric_trigger == GeometricTrigger::OnCommand;
  if (on_command && !fixation_requested_) return std::nullopt;
  if (!faces.both()) return acquisition_.update(faces, head);
  acquisition_.found();
  if (!on_command && facesOnTarget(faces, context_.camera, context_.control.converge_tolerance_px)) {
    return std::nullopt;
  }
  fixation_requested_ = false;
  return fixation(faces, head);
}

}  // namespace vergence::control

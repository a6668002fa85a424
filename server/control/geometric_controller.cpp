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

std::optional<ControlCommand> GeometricController::fixation(const vision::StereoFaces& faces,
                                                            const HeadState& head) const {
  const auto& left = *faces.eyes[0];
  const auto& right = *faces.eyes[1];
  ControlCommand command;
  command.fixation = true;
  command.reason = "fixate";
  // The rays as the eyes saw them: from where the joints were at the exposure (on a frame taken
  // while moving, not yet where they were sent), so the aim is absolute and a move under way
  // is not asked for twice.
  const geometry::HeadAngles& seen_from = head.exposure_angles;
  const auto hit = geometry::triangulateRays(context_.head, seen_from,
                                             context_.camera(geometry::Eye::Left).pixelToRay(left.centre),
                                             context_.camera(geometry::Eye::Right).pixelToRay(right.centre));
  // Per axis: an eye horizontally, tilt vertically, off by more than tolerance / sqrt(2) must
  // get there even when the correction is below its deadband; with both axes inside that,
  // the eye is inside the tolerance, so an unconverged head always has a decisive move left.
  const double axis_tolerance = context_.control.converge_tolerance_px / std::sqrt(2.0);
  const cv::Point2d left_centre = context_.camera(geometry::Eye::Left).centre();
  const cv::Point2d right_centre = context_.camera(geometry::Eye::Right).centre();
  const bool tilt_off = std::abs(0.5 * ((left.centre.y - left_centre.y) +
                                        (right.centre.y - right_centre.y))) > axis_tolerance;
  std::optional<geometry::HeadAngles> angles;
  if (hit) angles = aimAt(context_, hit->point_mm, seen_from, {true, !tilt_off});
  if (!angles) {
    // Rays that do not meet ahead (parallel, or a wrong pairing): each eye its own angle.
    angles = seen_from;
    angles->left_deg += geometry::vergenceCorrectionDeg(context_.camera(geometry::Eye::Left),
                                                        geometry::Eye::Left, left.centre);
    angles->right_deg += geometry::vergenceCorrectionDeg(context_.camera(geometry::Eye::Right),
                                                         geometry::Eye::Right, right.centre);
  }
  if (!context_.control.geometric_tilt || !hit) {
    // Tilt by each camera model's vertical angle of the face, averaged (positive down).
    const double vertical =
        0.5 * (context_.camera(geometry::Eye::Left).verticalAngle(left.centre) +
               context_.camera(geometry::Eye::Right).verticalAngle(right.centre));
    angles->tilt_deg = seen_from.tilt_deg - vertical * 180.0 / M_PI;
  }
  command.angles = *angles;
  // Only a frame taken at rest says the eye is off: mid-move the face is off-centre because the
  // eye has not arrived yet, and a decisive move there would overshoot a move already under way.
  const auto decisiveIf = [&head](bool off) {
    return off && !head.moving ? MovePolicy::Decisive : MovePolicy::HoldIfSmall;
  };
  // The eyes were aimed for this pan, so a fixation that turns the neck must get it there. aimAt
  // keeps pan only below its deadband; a reversal of just the deadband, which the planner
  // swallows under HoldIfSmall, left the eyes aimed for a pan never sent, and the same frame's
  // fixation came out the same every time (pursuit's still face stood 2.7 px off at 50 cm).
  command.policy[static_cast<int>(Joint::Pan)] =
      decisiveIf(angles->pan_deg != seen_from.pan_deg);
  command.policy[static_cast<int>(Joint::Tilt)] =
      decisiveIf(tilt_off);
  command.policy[static_cast<int>(Joint::Left)] =
      decisiveIf(std::abs(left.centre.x - left_centre.x) > axis_tolerance);
  command.policy[static_cast<int>(Joint::Right)] =
      decisiveIf(std::abs(right.centre.x - right_centre.x) > axis_tolerance);
  return command;
}

std::optional<ControlCommand> GeometricController::update(const vision::StereoFaces& faces,
                                                          const HeadState& head) {
  const bool on_command = context_.control.geometric_trigger == GeometricTrigger::OnCommand;
  if (on_command && !fixation_requested_) return std::nullopt;
  // The fixation asked for (the seed's space key, its depth protocol) is taken from a frame at
  // rest, as the seed took it: one decisive move from where the head stands.
  if (on_command && head.moving) return std::nullopt;
  if (!faces.both()) return acquisition_.update(faces, head);
  acquisition_.found();
  if (!on_command && facesOnTarget(faces, context_.cameras, context_.control.converge_tolerance_px)) {
    return std::nullopt;
  }
  fixation_requested_ = false;
  return fixation(faces, head);
}

}  // namespace vergence::control

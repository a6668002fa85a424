// Fuzzy vergence from the central windows' ZNCC and the gaze depth; version from the face.
#include "vergence/control/fuzzy_controller.hpp"

#include <algorithm>
#include <cmath>

#include "vergence/control/fuzzy_vergence_rules.hpp"
#include "vergence/geometry/triangulation.hpp"

namespace vergence::control {

namespace {

constexpr double kDegPerRad = 180.0 / M_PI;

// Where the face is from the eyes' axes, averaged over the eyes that see it: the conjugate
// error. The eyes' disparity cancels in the mean (half of it each way), which leaves it to the
// vergence.
struct VersionError {
  bool seen = false;
  double horizontal_deg = 0, vertical_deg = 0;  // positive right, positive down
  double horizontal_px = 0, vertical_px = 0;
};

VersionError versionError(const ControlContext& context, const vision::StereoFaces& faces) {
  VersionError out;
  int eyes = 0;
  for (int eye = 0; eye < 2; ++eye) {
    if (!faces.eyes[eye]) continue;
    const geometry::CameraModel& camera = context.cameras[eye];
    const cv::Point2d p = faces.eyes[eye]->centre;
    out.horizontal_deg += camera.horizontalAngle(p) * kDegPerRad;
    out.vertical_deg += camera.verticalAngle(p) * kDegPerRad;
    out.horizontal_px += p.x - camera.cx();
    out.vertical_px += p.y - camera.cy();
    ++eyes;
  }
  if (eyes == 0) return out;
  out.seen = true;
  out.horizontal_deg /= eyes;
  out.vertical_deg /= eyes;
  out.horizontal_px /= eyes;
  out.vertical_px /= eyes;
  return out;
}

}  // namespace

FuzzyController::FuzzyController(const ControlContext& context) : context_(context) {}

int FuzzyController::windowPx(const vision::StereoFaces& faces) const {
  for (const auto& face : faces.eyes) {
    if (!face) continue;
    const double size = 0.6 * std::min(face->box.width, face->box.height);
    return std::clamp(static_cast<int>(std::lround(size)), kMinWindowPx, kMaxWindowPx);
  }
  return kMaxWindowPx;
}

FuzzyVergence FuzzyController::vergence(const EyeImages& images, const vision::StereoFaces& faces,
                                        const HeadState& head) const {
  FuzzyVergence out;
  const auto gaze = geometry::seedDepthFromVergence(
      context_.head.baselineMm(), head.exposure_angles.left_deg, head.exposure_angles.right_deg);
  out.gaze_depth_mm = std::min(kFarthestMm, gaze.value_or(kFarthestMm));
  vision::CentralCorrelationParams params;
  params.window_px = windowPx(faces);
  out.correlation = vision::correlateCentres(
      images.gray[0], context_.camera(geometry::Eye::Left).centre(), images.gray[1],
      context_.camera(geometry::Eye::Right).centre(), params);
  if (!out.correlation) {
    out.direction = "flat";  // nothing to compare: no reason to move
    return out;
  }
  const vision::CentralCorrelation& c = *out.correlation;
  if (c.peak < kMinPeak || !c.peak_inside) {
    out.fuzzy_deg = fuzzy::vergenceStepDeg(c.zncc, out.gaze_depth_mm);
    out.step_deg = out.fuzzy_deg;
    out.direction = "rules";
    return out;
  }
  if (std::abs(c.peak_shift_px) <= kHoldShiftPx) {
    out.direction = "hold";
    return out;
  }
  // The content at the left eye's centre lies `peak_shift_px` from the right eye's: turning the
  // eyes together by that angle (in total) brings it onto both centres.
  const double fx = 0.5 * (context_.camera(geometry::Eye::Left).fx() +
                           context_.camera(geometry::Eye::Right).fx());
  const double match_deg = -std::atan(c.peak_shift_px / fx) * kDegPerRad;
  out.fuzzy_deg = fuzzy::vergenceStepSizeDeg(c.zncc, out.gaze_depth_mm);
  double magnitude = std::min(out.fuzzy_deg, std::abs(match_deg));
  // Near the match the rules answer "zero" for a window still a pixel off: at least a servo
  // quantum per eye, so that the last pixel closes too.
  magnitude = std::max(magnitude, std::min(std::abs(match_deg), 2 * context_.servoStepDeg()));
  out.step_deg = std::copysign(magnitude, match_deg);
  out.direction = "match";
  return out;
}

std::optional<ControlCommand> FuzzyController::step(const vision::StereoFaces& faces,
                                                    const HeadState& head,
                                                    const EyeImages* images) const {
  const VersionError version = versionError(context_, faces);
  const double step_deg = images ? vergence(*images, faces, head).step_deg : 0.0;
  const double tolerance = context_.control.converge_tolerance_px;
  const bool aim_off = version.seen && std::abs(version.horizontal_px) > 0.5 * tolerance;
  const bool tilt_off = version.seen && std::abs(version.vertical_px) > tolerance / std::sqrt(2.0);
  if (step_deg == 0 && !aim_off && !tilt_off) return std::nullopt;

  ControlCommand command;
  command.reason = "fuzzy";
  geometry::HeadAngles& a = command.angles;
  // Steps from where the eyes were when the images were taken (mid-move, not yet the targets).
  const geometry::HeadAngles& seen_from = head.exposure_angles;
  a = seen_from;
  // Total vergence and the eyes' common direction (positive right); the eyes are set from both.
  const double total = seen_from.left_deg + seen_from.right_deg + step_deg;
  double common = 0.5 * (seen_from.left_deg - seen_from.right_deg);
  if (version.seen) {
    common += version.horizontal_deg;
    // The neck takes the version when it is worth a move of its own; the eyes keep what is
    // below its deadband, as they keep the fine part in the other modes.
    const double pan_qus = std::abs(common) * context_.qusPerDegree(Joint::Pan);
    if (pan_qus >= context_.servos.joint(Joint::Pan).deadband_qus) {
      a.pan_deg += common;
      common = 0;
    }
    a.tilt_deg = seen_from.tilt_deg - version.vertical_deg;
  }
  a.left_deg = 0.5 * total + common;
  a.right_deg = 0.5 * total - common;
  // Decisive only from a frame at rest: mid-move the face is off because the tilt is on its way.
  command.policy[static_cast<int>(Joint::Tilt)] =
      tilt_off && !head.moving ? MovePolicy::Decisive : MovePolicy::HoldIfSmall;
  return command;
}

std::optional<ControlCommand> FuzzyController::update(const vision::StereoFaces& faces,
                                                      const HeadState& head) {
  return step(faces, head, nullptr);
}

std::optional<ControlCommand> FuzzyController::updateWithImages(const vision::StereoFaces& faces,
                                                                const HeadState& head,
                                                                const EyeImages& images) {
  return step(faces, head, &images);
}

}  // namespace vergence::control

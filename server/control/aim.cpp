// Fixating a point with the neck clamped to its range.
#include "vergence/control/aim.hpp"

#include <algorithm>
#include <cmath>


namespace vergence::control {

namespace {

double clampToRange(const ControlContext& context, Joint joint, double angle_deg) {
  const geometry::AngleRange range = context.range(joint);
  return std::clamp(angle_deg, range.low_deg, range.high_deg);
}

double keepIfSmall(const ControlContext& context, Joint joint, double wanted_deg,
                   double current_deg, bool keep) {
  if (!keep) return wanted_deg;
  const double change_qus = std::abs(wanted_deg - current_deg) * context.qusPerDegree(joint);
  return change_qus < context.servos.joint(joint).deadband_qus ? current_deg : wanted_deg;
}

}  // namespace

std::optional<geometry::HeadAngles> aimAt(const ControlContext& context, const cv::Vec3d& point_mm,
                                          const geometry::HeadAngles& current,
                                          KeepSmallNeckMoves keep) {
  const auto ideal = context.head.lookAt(point_mm);
  if (!ideal) return std::nullopt;
  const double pan_deg = keepIfSmall(context, Joint::Pan,
                                     clampToRange(context, Joint::Pan, ideal->pan_deg),
                                     current.pan_deg, keep.pan);
  const double tilt_deg = keepIfSmall(context, Joint::Tilt,
                                      clampToRange(context, Joint::Tilt, ideal->tilt_deg),
                                      current.tilt_deg, keep.tilt);
  if (pan_deg == ideal->pan_deg && tilt_deg == ideal->tilt_deg) return ideal;
  return context.head.vergeOn(point_mm, pan_deg, tilt_deg);
}

cv::Vec3d pointAhead(const ControlContext& context, double pan_deg, double tilt_deg,
                     double depth_mm) {
  const geometry::Pose head = context.head.headPose({pan_deg, tilt_deg, 0, 0});
  return head.toWorld(cv::Vec3d(0, 0, depth_mm));
}

}  // namespace vergence::control

// Forward and inverse kinematics of the pan-tilt-vergence head (contract's frame).
#include "vergence/geometry/head_kinematics.hpp"

#include <cmath>

namespace vergence::geometry {

namespace {
constexpr double kDeg = M_PI / 180.0;
constexpr double kRad = 180.0 / M_PI;
}  // namespace

cv::Matx33d rotationAboutY(double a) {
  const double c = std::cos(a), s = std::sin(a);
  // Turns +z toward +x: positive pan looks to the head's right.
  return {c, 0, s, 0, 1, 0, -s, 0, c};
}

cv::Matx33d rotationAboutX(double a) {
  const double c = std::cos(a), s = std::sin(a);
  // Turns +z toward -y: positive tilt looks up (y is down).
  return {1, 0, 0, 0, c, -s, 0, s, c};
}

Pose HeadKinematics::headPose(const HeadAngles& a) const {
  // The tilt servo rides on the pan servo: tilt about the panned x axis.
  return {rotationAboutY(a.pan_deg * kDeg) * rotationAboutX(a.tilt_deg * kDeg), {0, 0, 0}};
}

Pose HeadKinematics::eyePose(const HeadAngles& a, Eye eye) const {
  const Pose head = headPose(a);
  const double side = eye == Eye::Left ? -1.0 : 1.0;
  // Positive vergence turns each eye inward: the left toward +x, the right toward -x.
  const double turn = eye == Eye::Left ? a.left_deg : -a.right_deg;
  const cv::Matx33d rotation = head.rotation * rotationAboutY(turn * kDeg);
  // The optical centre lies on the optical axis, so aiming the axis at a point needs the same
  // angle wherever along it the centre sits; only rays off the axis start elsewhere.
  return {rotation, head.rotation * cv::Vec3d(side * baseline_mm_ / 2.0, 0, 0) +
                        rotation * cv::Vec3d(0, 0, ahead_mm_)};
}

std::optional<HeadAngles> HeadKinematics::lookAt(const cv::Vec3d& p) const {
  const double horizontal = std::hypot(p[0], p[2]);
  if (p[2] <= 0 || horizontal < 1e-9) return std::nullopt;
  HeadAngles a;
  a.pan_deg = std::atan2(p[0], p[2]) * kRad;
  a.tilt_deg = std::atan2(-p[1], horizontal) * kRad;
  const double distance = cv::norm(p);
  a.left_deg = a.right_deg = std::atan2(baseline_mm_ / 2.0, distance) * kRad;
  return a;
}

std::optional<HeadAngles> HeadKinematics::vergeOn(const cv::Vec3d& p, double pan_deg,
                                                  double tilt_deg) const {
  HeadAngles a{pan_deg, tilt_deg, 0, 0};
  const cv::Vec3d local = headPose(a).toLocal(p);
  // Each eye turns about its own vertical axis, so only the horizontal projection counts.
  const double b2 = baseline_mm_ / 2.0;
  if (local[2] <= 1e-9) return std::nullopt;
  a.left_deg = std::atan2(local[0] + b2, local[2]) * kRad;
  a.right_deg = std::atan2(b2 - local[0], local[2]) * kRad;
  return a;
}

std::optional<cv::Vec3d> HeadKinematics::pointOnRayAtDepth(const HeadAngles& a, Eye eye,
                                                           const cv::Vec3d& ray_camera,
                                                           double depth_mm) const {
  const Pose head = headPose(a);
  const Pose cam = eyePose(a, eye);
  const cv::Vec3d origin = head.toLocal(cam.position);
  const cv::Vec3d direction = head.rotation.t() * (cam.rotation * ray_camera);
  if (direction[2] <= 1e-12) return std::nullopt;
  const double t = (depth_mm - origin[2]) / direction[2];
  if (t <= 0) return std::nullopt;
  return head.toWorld(origin + t * direction);
}

double HeadKinematics::depthOf(const HeadAngles& a, const cv::Vec3d& p) const {
  return headPose(a).toLocal(p)[2];
}

}  // namespace vergence::geometry

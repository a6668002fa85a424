// Depth from the vergence angles (Algorithm 4) and from the closest approach of two rays.
#include "vergence/geometry/triangulation.hpp"

#include <cmath>

namespace vergence::geometry {

std::optional<double> seedDepthFromVergence(double baseline_mm, double left_deg, double right_deg) {
  // The seed's form: with L' = 90 - left, R' = 90 - right, Z = b tanL' tanR' / (tanL' + tanR').
  // Written with cotangents it is b / (tan(left) + tan(right)), which stays finite at 0 deg.
  const double sum = std::tan(left_deg * M_PI / 180.0) + std::tan(right_deg * M_PI / 180.0);
  if (sum <= 1e-12) return std::nullopt;  // parallel or diverging: no meeting point ahead
  return baseline_mm / sum;
}

std::optional<Triangulation> triangulateRays(const HeadKinematics& head, const HeadAngles& angles,
                                             const cv::Vec3d& left_ray_camera,
                                             const cv::Vec3d& right_ray_camera) {
  // Met in the head's horizontal plane, not at the rays' closest approach in space. Both eyes
  // sit on the baseline and turn about the head's vertical axis, so depth lives in the
  // horizontal disparity alone; a vertical one that no joint can take out (an eye pitched
  // against the other, a principal point off: 11 px on a foreign head, uncalibrated) only
  // skews the rays. The closest approach of rays that drift apart vertically with distance
  // lies nearer than their horizontal crossing: that head fixated a face at 140 cm at 127 cm
  // and, its eyes aimed there, never centred it. A ray's shadow on the plane goes through the
  // shadow of any point on it, so rays that truly meet still meet at that point.
  const Pose head_pose = head.headPose(angles);
  const Pose lp = head.eyePose(angles, Eye::Left);
  const Pose rp = head.eyePose(angles, Eye::Right);
  const cv::Vec3d o1 = head_pose.toLocal(lp.position), o2 = head_pose.toLocal(rp.position);
  const cv::Vec3d d1 = head_pose.rotation.t() * cv::normalize(lp.rotation * left_ray_camera);
  const cv::Vec3d d2 = head_pose.rotation.t() * cv::normalize(rp.rotation * right_ray_camera);
  // o1 + s d1 and o2 + t d2 agree in x and z: s d1 - t d2 = o2 - o1 there.
  const double cross = d1[0] * d2[2] - d1[2] * d2[0];
  const double lengths = std::hypot(d1[0], d1[2]) * std::hypot(d2[0], d2[2]);
  if (lengths < 1e-12 || std::abs(cross) < 1e-6 * lengths) return std::nullopt;  // parallel
  const cv::Vec3d w = o2 - o1;
  const double s = (w[0] * d2[2] - w[2] * d2[0]) / cross;   // along the left ray
  const double t = (w[0] * d1[2] - w[2] * d1[0]) / cross;   // along the right ray
  if (s <= 0 || t <= 0) return std::nullopt;
  const cv::Vec3d p1 = o1 + s * d1;
  const cv::Vec3d p2 = o2 + t * d2;
  Triangulation result;
  result.point_mm = head_pose.toWorld(0.5 * (p1 + p2));
  result.depth_mm = head.depthOf(angles, result.point_mm);
  result.ray_gap_mm = cv::norm(p1 - p2);  // vertical only: how far the rays pass apart there
  return result;
}

std::optional<Triangulation> fixationPoint(const HeadKinematics& head, const HeadAngles& angles) {
  return triangulateRays(head, angles, {0, 0, 1}, {0, 0, 1});
}

}  // namespace vergence::geometry

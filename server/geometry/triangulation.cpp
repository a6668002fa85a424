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
  const Pose lp = head.eyePose(angles, Eye::Left);
  const Pose rp = head.eyePose(angles, Eye::Right);
  const cv::Vec3d d1 = cv::normalize(lp.rotation * left_ray_camera);
  const cv::Vec3d d2 = cv::normalize(rp.rotation * right_ray_camera);
  const cv::Vec3d w0 = lp.position - rp.position;
  const double b = d1.dot(d2), d = d1.dot(w0), e = d2.dot(w0);
  const double denom = 1.0 - b * b;
  if (denom < 1e-12) return std::nullopt;
  const double s = (b * e - d) / denom;  // along the left ray
  const double t = (e - b * d) / denom;  // along the right ray
  if (s <= 0 || t <= 0) return std::nullopt;
  const cv::Vec3d p1 = lp.position + s * d1;
  const cv::Vec3d p2 = rp.position + t * d2;
  Triangulation result;
  result.point_mm = 0.5 * (p1 + p2);
  result.depth_mm = head.depthOf(angles, result.point_mm);
  result.ray_gap_mm = cv::norm(p1 - p2);
  return result;
}

std::optional<Triangulation> fixationPoint(const HeadKinematics& head, const HeadAngles& angles) {
  return triangulateRays(head, angles, {0, 0, 1}, {0, 0, 1});
}

}  // namespace vergence::geometry

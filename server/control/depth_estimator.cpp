// Depth from triangulation and from the vergence angles, with an error bar.
#include "vergence/control/depth_estimator.hpp"

#include <cmath>

#include "vergence/control/joint_angles.hpp"
#include "vergence/geometry/triangulation.hpp"
#include "vergence/geometry/uncertainty.hpp"

namespace vergence::control {

double calibrationDepthSigmaMm(const ControlContext& context, const geometry::HeadAngles& angles,
                               const cv::Vec3d& left_ray, const cv::Vec3d& right_ray,
                               const VergenceCovariance& covariance) {
  constexpr double kStepDeg = 0.01;
  const auto depthWith = [&](double left_shift, double right_shift) -> std::optional<double> {
    geometry::HeadAngles moved = angles;
    moved.left_deg += left_shift;
    moved.right_deg += right_shift;
    const auto hit = geometry::triangulateRays(context.head, moved, left_ray, right_ray);
    if (!hit) return std::nullopt;
    return hit->depth_mm;
  };
  const auto left_plus = depthWith(kStepDeg, 0), left_minus = depthWith(-kStepDeg, 0);
  const auto right_plus = depthWith(0, kStepDeg), right_minus = depthWith(0, -kStepDeg);
  if (!left_plus || !left_minus || !right_plus || !right_minus) return 0;
  const double slope_left = (*left_plus - *left_minus) / (2 * kStepDeg);    // mm per degree
  const double slope_right = (*right_plus - *right_minus) / (2 * kStepDeg);
  const auto nominal = [&](Joint joint, double physical_deg) {
    const geometry::JointCalibration& c = context.calibration(joint);
    return (physical_deg - c.offset_deg) / c.scale;
  };
  const double gradient[4] = {slope_left, slope_left * nominal(Joint::Left, angles.left_deg),
                              slope_right, slope_right * nominal(Joint::Right, angles.right_deg)};
  double variance = 0;
  for (int a = 0; a < 4; ++a) {
    for (int b = 0; b < 4; ++b) variance += gradient[a] * covariance[4 * a + b] * gradient[b];
  }
  return std::sqrt(std::max(0.0, variance));
}

namespace {

// Each eye's ray to its face and where the two meet, seen from `angles`.
struct FaceSight {
  cv::Vec3d left_ray, right_ray;
  geometry::Triangulation hit;
};

std::optional<FaceSight> faceSight(const ControlContext& context, const geometry::HeadAngles& angles,
                                   const vision::StereoFaces& faces) {
  if (!faces.both()) return std::nullopt;
  FaceSight sight;
  sight.left_ray = context.camera(geometry::Eye::Left).pixelToRay(faces.eyes[0]->centre);
  sight.right_ray = context.camera(geometry::Eye::Right).pixelToRay(faces.eyes[1]->centre);
  const auto hit = geometry::triangulateRays(context.head, angles, sight.left_ray, sight.right_ray);
  if (!hit) return std::nullopt;
  sight.hit = *hit;
  return sight;
}

}  // namespace

std::optional<DepthReading> estimateDepth(const ControlContext& context,
                                          const geometry::HeadAngles& angles,
                                          const vision::StereoFaces& faces,
                                          const std::optional<VergenceCovariance>& calibration) {
  const auto sight = faceSight(context, angles, faces);
  if (!sight) return std::nullopt;
  const auto& [left_ray, right_ray, hit] = *sight;
  DepthReading reading;
  reading.depth_mm = hit.depth_mm;
  reading.point_mm = hit.point_mm;
  reading.ray_gap_mm = hit.ray_gap_mm;
  reading.refined = faces.match_score.has_value();
  reading.sigma_mm = geometry::depthUncertaintyMm(
      {hit.depth_mm, context.head.baselineMm(),
       0.5 * (context.camera(geometry::Eye::Left).fx() + context.camera(geometry::Eye::Right).fx()),
       reading.refined ? kRefinedSigmaPx : kBoxSigmaPx, context.servoStepDeg()});
  if (calibration) {
    reading.calibration_sigma_mm =
        calibrationDepthSigmaMm(context, angles, left_ray, right_ray, *calibration);
    reading.sigma_mm = std::hypot(reading.sigma_mm, reading.calibration_sigma_mm);
  }
  reading.seed_depth_mm = geometry::seedDepthFromVergence(context.head.baselineMm(),
                                                          angles.left_deg, angles.right_deg);
  return reading;
}

std::optional<double> poseDepthSigmaMm(const ControlContext& context,
                                       const geometry::HeadAngles& angles,
                                       const vision::StereoFaces& faces,
                                       const std::array<double, 4>& sigma_deg) {
  const auto sight = faceSight(context, angles, faces);
  if (!sight) return std::nullopt;
  const auto& [left_ray, right_ray, hit] = *sight;
  double variance = 0;
  for (Joint joint : kAllJoints) {
    const double sigma = sigma_deg[static_cast<int>(joint)];
    if (sigma <= 0) continue;
    geometry::HeadAngles moved = angles;
    jointAngle(moved, joint) += sigma;
    const auto other = geometry::triangulateRays(context.head, moved, left_ray, right_ray);
    if (!other) return std::nullopt;
    variance += (other->depth_mm - hit.depth_mm) * (other->depth_mm - hit.depth_mm);
  }
  return std::sqrt(variance);
}

}  // namespace vergence::control

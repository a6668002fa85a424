// Depth from triangulation and from the vergence angles, with an error bar.
#include "vergence/control/depth_estimator.hpp"

#include "vergence/geometry/triangulation.hpp"
#include "vergence/geometry/uncertainty.hpp"

namespace vergence::control {

std::optional<DepthReading> estimateDepth(const ControlContext& context,
                                          const geometry::HeadAngles& angles,
                                          const vision::StereoFaces& faces) {
  if (!faces.both()) return std::nullopt;
  const auto hit = geometry::triangulateRays(context.head, angles,
                                             context.camera(geometry::Eye::Left).pixelToRay(faces.eyes[0]->centre),
                                             context.camera(geometry::Eye::Right).pixelToRay(faces.eyes[1]->centre));
  if (!hit) return std::nullopt;
  DepthReading reading;
  reading.depth_mm = hit->depth_mm;
  reading.point_mm = hit->point_mm;
  reading.ray_gap_mm = hit->ray_gap_mm;
  reading.refined = faces.match_score.has_value();
  reading.sigma_mm = geometry::depthUncertaintyMm(
      {hit->depth_mm, context.head.baselineMm(),
       0.5 * (context.camera(geometry::Eye::Left).fx() + context.camera(geometry::Eye::Right).fx()),
       reading.refined ? kRefinedSigmaPx : kBoxSigmaPx, context.servoStepDeg()});
  reading.seed_depth_mm = geometry::seedDepthFromVergence(context.head.baselineMm(),
                                                          angles.left_deg, angles.right_deg);
  return reading;
}

}  // namespace vergence::control

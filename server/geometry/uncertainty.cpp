// Depth error bars from pixel jitter and servo quantisation.
#include "vergence/geometry/uncertainty.hpp"

#include <cmath>

namespace vergence::geometry {

double depthSensitivityMmPerRad(double depth_mm, double baseline_mm) {
  // Z = b / (tanL + tanR); near the axis dZ / d(L + R) ~ -Z^2 / b.
  return depth_mm * depth_mm / baseline_mm;
}

double depthUncertaintyMm(const DepthUncertaintyInputs& in) {
  // Each eye contributes independently; the sum of two angles has sqrt(2) times the sigma.
  const double pixel_rad = in.pixel_sigma_px / in.focal_px;
  const double servo_rad = (in.servo_step_deg * M_PI / 180.0) / std::sqrt(12.0);
  const double per_eye = std::hypot(pixel_rad, servo_rad);
  return depthSensitivityMmPerRad(in.depth_mm, in.baseline_mm) * std::sqrt(2.0) * per_eye;
}

}  // namespace vergence::geometry

// Depth uncertainty: how far a reading may be off from pixel quantisation or detection jitter
// and from servo quantisation, dZ ~ Z^2 / b * dtheta.
#pragma once

namespace vergence::geometry {

struct DepthUncertaintyInputs {
  double depth_mm;            // the reading
  double baseline_mm;
  double focal_px;            // fx of the cameras
  double pixel_sigma_px;      // jitter of the measured disparity per eye (px)
  double servo_step_deg;      // one servo quantum (1 qus / qus_per_degree) or the deadband
};

// One-sigma depth error in mm, combining both sources in quadrature: each eye's angle is
// uncertain by (pixel jitter / fx) and by half a servo quantum (uniform: step / sqrt(12)).
double depthUncertaintyMm(const DepthUncertaintyInputs& inputs);
// d depth / d (sum of vergence angles) at a depth: Z^2 / b (per radian), the sensitivity.
double depthSensitivityMmPerRad(double depth_mm, double baseline_mm);

}  // namespace vergence::geometry

// The geometric vergence correction, exact through the camera model.
#include "vergence/geometry/vergence_step.hpp"

#include <cmath>

namespace vergence::geometry {

double vergenceCorrectionDeg(const CameraModel& camera, Eye eye, cv::Point2d pixel) {
  const double toward_right = camera.horizontalAngle(pixel) * 180.0 / M_PI;
  // Turning toward the head's right is inward for the left eye, outward for the right one.
  return eye == Eye::Left ? toward_right : -toward_right;
}

double seedGeometricMagnitudeDeg(double previous_depth_mm, double fov_deg, double offset_px,
                                 double half_width_px) {
  const double opposite = previous_depth_mm * std::tan(fov_deg * M_PI / 360.0);
  const double offset_mm = opposite * (offset_px / half_width_px);
  return std::atan(offset_mm / previous_depth_mm) * 180.0 / M_PI;
}

}  // namespace vergence::geometry

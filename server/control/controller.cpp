// Helpers shared by the controllers and the loop.
#include "vergence/control/controller.hpp"

#include <algorithm>
#include <limits>

namespace vergence::control {

double worstOffsetPx(const vision::StereoFaces& faces, const geometry::CameraModel& camera) {
  if (!faces.both()) return std::numeric_limits<double>::infinity();
  return std::max(cv::norm(faces.eyes[0]->centre - camera.centre()),
                  cv::norm(faces.eyes[1]->centre - camera.centre()));
}

bool facesOnTarget(const vision::StereoFaces& faces, const geometry::CameraModel& camera,
                   double tolerance_px) {
  return worstOffsetPx(faces, camera) <= tolerance_px;
}

}  // namespace vergence::control

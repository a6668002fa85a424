// Helpers shared by the controllers and the loop.
#include "vergence/control/controller.hpp"

#include <algorithm>
#include <limits>

namespace vergence::control {

double worstOffsetPx(const vision::StereoFaces& faces,
                     const std::array<geometry::CameraModel, 2>& cameras) {
  if (!faces.both()) return std::numeric_limits<double>::infinity();
  return std::max(cv::norm(faces.eyes[0]->centre - cameras[0].centre()),
                  cv::norm(faces.eyes[1]->centre - cameras[1].centre()));
}

bool facesOnTarget(const vision::StereoFaces& faces,
                   const std::array<geometry::CameraModel, 2>& cameras, double tolerance_px) {
  return worstOffsetPx(faces, cameras) <= tolerance_px;
}

}  // namespace vergence::control

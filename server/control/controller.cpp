// Helpers shared by the controllers and the loop.
#include "vergence/control/controller.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vergence::control {

double worstOffsetPx(const vision::StereoFaces& faces,
                     const std::array<geometry::CameraModel, 2>& cameras) {
  if (!faces.both()) return std::numeric_limits<double>::infinity();
  const cv::Point2d left = faces.eyes[0]->centre - cameras[0].centre();
  const cv::Point2d right = faces.eyes[1]->centre - cameras[1].centre();
  // The eyes turn only about their vertical axes and the tilt moves both images together, so
  // a vertical disparity between them (eyes mounted at slightly different pitch, principal
  // points off) is beyond every joint: judged per eye, a head with one would never converge
  // (seed-like heads 6 and 7 hunted or stood 2.8-8 px apart until the 20 s were up). Each eye
  // is judged on its own horizontal offset and the pair's mean vertical one, which the tilt
  // controls; the fit learns the disparity itself (eyes.vertical_skew_px).
  const double vertical = 0.5 * (left.y + right.y);
  return std::max(std::hypot(left.x, vertical), std::hypot(right.x, vertical));
}

bool facesOnTarget(const vision::StereoFaces& faces,
                   const std::array<geometry::CameraModel, 2>& cameras, double tolerance_px) {
  return worstOffsetPx(faces, cameras) <= tolerance_px;
}

}  // namespace vergence::control

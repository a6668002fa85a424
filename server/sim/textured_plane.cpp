// Building a textured plane and its mip-map pyramid.
#include "vergence/sim/textured_plane.hpp"

#include <opencv2/imgproc.hpp>

namespace vergence::sim {

TexturedPlane TexturedPlane::make(const cv::Mat& texture, const cv::Vec3d& origin,
                                  const cv::Vec3d& u_step, const cv::Vec3d& v_step, int levels) {
  TexturedPlane plane{{texture}, origin, u_step, v_step};
  while (static_cast<int>(plane.pyramid.size()) < levels) {
    const cv::Mat& last = plane.pyramid.back();
    if (last.cols < 16 || last.rows < 16) break;
    cv::Mat next;
    cv::pyrDown(last, next);
    plane.pyramid.push_back(next);
  }
  return plane;
}

std::array<cv::Vec3d, 4> TexturedPlane::corners() const {
  const double w = size().width, h = size().height;
  return {pointAt(0, 0), pointAt(w, 0), pointAt(w, h), pointAt(0, h)};
}

}  // namespace vergence::sim

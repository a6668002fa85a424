// A flat rectangle in the base frame with an image on it: the renderer's only primitive.
// Texture coordinates use pixel edges (pixel i spans [i, i+1]), as the camera model does.
#pragma once

#include <array>
#include <opencv2/core.hpp>
#include <vector>

namespace vergence::sim {

struct TexturedPlane {
  // Level 0 is the full texture; each next level is cv::pyrDown of the last (mip-mapping, so
  // a distant wall is prefiltered rather than aliased).
  std::vector<cv::Mat> pyramid;
  cv::Vec3d origin;  // the texture's top-left corner (edge 0, 0), mm in the base frame
  cv::Vec3d u_step;  // mm per texture pixel along the image's columns
  cv::Vec3d v_step;  // mm per texture pixel along its rows

  // `texture` BGR 8 bit; `levels` pyramid levels at most (fewer if it gets too small).
  static TexturedPlane make(const cv::Mat& texture, const cv::Vec3d& origin,
                            const cv::Vec3d& u_step, const cv::Vec3d& v_step, int levels = 5);

  cv::Size size() const { return pyramid.front().size(); }
  cv::Vec3d pointAt(double u, double v) const { return origin + u * u_step + v * v_step; }
  // The four corners: top-left, top-right, bottom-right, bottom-left.
  std::array<cv::Vec3d, 4> corners() const;
};

}  // namespace vergence::sim

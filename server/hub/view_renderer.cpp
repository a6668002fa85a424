// Composition and overlay of the served views; the only drawing code in the server.
#include "vergence/hub/view_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <opencv2/imgproc.hpp>

namespace vergence::hub {
namespace {

const cv::Scalar kTrackedColour{80, 220, 80};    // BGR green: found in the tracking window
const cv::Scalar kSearchColour{40, 200, 255};    // amber: found by a full-frame search
const cv::Scalar kCrossColour{255, 200, 60};     // cyan-ish centre cross
const cv::Scalar kTextColour{255, 255, 255};

std::string depthLabel(const loop::Annotations& annotations) {
  if (!annotations.depth_mm) return "depth --";
  char text[64];
  if (annotations.depth_sigma_mm) {
    std::snprintf(text, sizeof text, "%.0f mm +/- %.0f", *annotations.depth_mm, *annotations.depth_sigma_mm);
  } else {
    std::snprintf(text, sizeof text, "%.0f mm", *annotations.depth_mm);
  }
  return text;
}

void drawCross(cv::Mat& image, int thickness) {
  const cv::Point centre{image.cols / 2, image.rows / 2};
  const int arm = std::max(8, image.cols / 40);
  cv::line(image, centre - cv::Point{arm, 0}, centre + cv::Point{arm, 0}, kCrossColour, thickness);
  cv::line(image, centre - cv::Point{0, arm}, centre + cv::Point{0, arm}, kCrossColour, thickness);
}

void drawLabel(cv::Mat& image, const std::string& text, double scale, int thickness) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, thickness, &baseline);
  const cv::Point origin{8, 8 + size.height};
  cv::rectangle(image, cv::Rect{4, 4, size.width + 8, size.height + baseline + 8}, cv::Scalar{0, 0, 0},
                cv::FILLED);
  cv::putText(image, text, origin, cv::FONT_HERSHEY_SIMPLEX, scale, kTextColour, thickness, cv::LINE_AA);
}

cv::Mat eyeImage(const rig::StereoFrame& frame, const loop::Annotations& annotations, int eye,
                 bool overlay) {
  const cv::Mat& source = eye == 0 ? frame.left.image : frame.right.image;
  if (source.empty() || !overlay) return source;
  cv::Mat copy = source.channels() == 1 ? cv::Mat{} : source.clone();
  if (source.channels() == 1) cv::cvtColor(source, copy, cv::COLOR_GRAY2BGR);
  drawOverlay(copy, annotations, eye);
  return copy;
}

}  // namespace

void drawOverlay(cv::Mat& image, const loop::Annotations& annotations, int eye_index) {
  const int thickness = std::max(1, image.cols / 320);
  drawCross(image, thickness);
  if (const auto& face = annotations.faces[static_cast<std::size_t>(eye_index)]) {
    const cv::Rect box{cv::Point(static_cast<int>(std::lround(face->box.x)), static_cast<int>(std::lround(face->box.y))),
                       cv::Size(static_cast<int>(std::lround(face->box.width)), static_cast<int>(std::lround(face->box.height)))};
    const cv::Scalar colour = face->tracked ? kTrackedColour : kSearchColour;
    cv::rectangle(image, box, colour, thickness + 1);
    cv::circle(image, cv::Point(static_cast<int>(std::lround(face->centre.x)), static_cast<int>(std::lround(face->centre.y))),
               thickness + 2, colour, cv::FILLED);
  }
  drawLabel(image, depthLabel(annotations), image.cols / 900.0 + 0.2, thickness);
}

cv::Mat renderView(const rig::StereoFrame& frame, const loop::Annotations& annotations,
                   const StreamOptions& options) {
  cv::Mat view;
  if (options.view == View::Stereo) {
    const cv::Mat left = eyeImage(frame, annotations, 0, options.overlay);
    cv::Mat right = eyeImage(frame, annotations, 1, options.overlay);
    if (left.empty() || right.empty()) return {};
    if (right.size() != left.size() || right.type() != left.type()) {
      cv::Mat fitted;
      cv::resize(right, fitted, left.size());
      right = fitted;
    }
    cv::hconcat(left, right, view);
  } else {
    view = eyeImage(frame, annotations, options.view == View::Left ? 0 : 1, options.overlay);
  }
  if (view.empty() || options.width <= 0 || options.width == view.cols) return view;
  const int height = std::max(1, static_cast<int>(std::lround(view.rows * double(options.width) / view.cols)));
  cv::Mat scaled;
  cv::resize(view, scaled, cv::Size{options.width, height}, 0, 0,
             options.width < view.cols ? cv::INTER_AREA : cv::INTER_LINEAR);
  return scaled;
}

}  // namespace vergence::hub

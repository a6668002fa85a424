// How far one view moved between two frames: phase correlation of the grey images (windowed,
// so the frame's edges do not dominate), sub-pixel. The background is most of a frame, so a
// turn of the camera shows as one shift of the whole image.
#pragma once

#include <opencv2/core.hpp>

namespace vergence::calibration {

struct ImageShift {
  cv::Point2d shift;     // where the content of `before` is found in `after`, minus where it was (px)
  double response = 0;   // phase correlation peak, 0..1: how much of the image moved as one
};

// `before`, `after`: BGR or grey 8-bit images of one size.
ImageShift measureShift(const cv::Mat& before, const cv::Mat& after);

// The grey image phase correlation works on (float, one channel).
cv::Mat correlationImage(const cv::Mat& image);
ImageShift measureShiftPrepared(const cv::Mat& before_grey, const cv::Mat& after_grey);

}  // namespace vergence::calibration

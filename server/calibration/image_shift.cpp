// Phase correlation between two frames of one camera.
#include "vergence/calibration/image_shift.hpp"

#include <opencv2/imgproc.hpp>

namespace vergence::calibration {

cv::Mat correlationImage(const cv::Mat& image) {
  cv::Mat grey;
  if (image.channels() == 3) {
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  } else {
    grey = image;
  }
  cv::Mat f;
  grey.convertTo(f, CV_32F);
  return f;
}

ImageShift measureShiftPrepared(const cv::Mat& before, const cv::Mat& after) {
  cv::Mat window;
  cv::createHanningWindow(window, before.size(), CV_32F);
  double response = 0;
  // phaseCorrelate(a, b) answers the translation that takes a onto b.
  const cv::Point2d shift = cv::phaseCorrelate(before, after, window, &response);
  return {shift, response};
}

ImageShift measureShift(const cv::Mat& before, const cv::Mat& after) {
  return measureShiftPrepared(correlationImage(before), correlationImage(after));
}

}  // namespace vergence::calibration

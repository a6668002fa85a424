// How far a camera's whole view moved between two frames, cheaply enough to run on the loop
// thread for every frame while a latency experiment is under way: the image's column and row
// means (its profiles across and down) matched by normalised cross-correlation, sub-pixel.
// A turn of the camera shifts the background, most of a frame, as one; 2-D phase correlation
// would say the same at some 20 times the cost.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

namespace vergence::loop {

struct ViewProfile {
  std::vector<float> across;  // mean grey level of each column (half size)
  std::vector<float> down;    // of each row
};

// `bgr`: an 8-bit BGR or grey image.
ViewProfile viewProfile(const cv::Mat& bgr);

// Where the content of `before` is found in `after`, minus where it was (full-size pixels),
// searched up to `max_px` either way in each direction.
cv::Point2d profileShift(const ViewProfile& before, const ViewProfile& after, double max_px);

}  // namespace vergence::loop

// What a cheap webcam's optics and sensor add to the ideal image: blur, then pixel noise,
// deterministic from a seed so a stepped run can be replayed frame for frame.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>

namespace vergence::sim {

class SensorEffects {
 public:
  // Gaussian blur of `blur_sigma` px and Gaussian noise of `noise_sigma` grey levels per pixel
  // and channel (0: none) for BGR 8-bit frames of `size`.
  SensorEffects(cv::Size size, double blur_sigma, double noise_sigma, unsigned seed);

  // `frame` and `eye` pick the noise: the same pair always gets the same noise. The noise is
  // a window of a bank twice the frame's size drawn once, at a place chosen per frame, since
  // drawing a frame's worth of Gaussian numbers costs as much as rendering the frame.
  void apply(cv::Mat& image, std::uint64_t frame, int eye) const;

  bool active() const { return blur_sigma_ > 0 || noise_sigma_ > 0; }
  double blurSigma() const { return blur_sigma_; }
  double noiseSigma() const { return noise_sigma_; }

 private:
  double blur_sigma_;
  double noise_sigma_;
  unsigned seed_;
  cv::Mat bank_;  // CV_16SC3, 2x the frame in each direction; empty without noise
};

}  // namespace vergence::sim

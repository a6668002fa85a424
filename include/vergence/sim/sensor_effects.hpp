// What a cheap webcam's optics and sensor add to the ideal image: blur, then pixel noise,
// deterministic from a seed so a stepped run can be replayed frame for frame.
#pragma once

#include <cstdint>

#include <opencv2/core.hpp>

namespace vergence::sim {

// Gaussian blur of `blur_sigma` px (0: none), then Gaussian noise of `noise_sigma` grey levels
// per pixel and channel (0: none), drawn from `noise_seed`.
void applySensorEffects(cv::Mat& image, double blur_sigma, double noise_sigma,
                        std::uint64_t noise_seed);

// A seed for one eye's frame, mixed so neighbouring frames get unrelated noise.
std::uint64_t frameNoiseSeed(unsigned sim_seed, std::uint64_t sequence, int eye);

}  // namespace vergence::sim

// Blur and noise for the simulated sensor.
#include "vergence/sim/sensor_effects.hpp"

#include <opencv2/imgproc.hpp>

namespace vergence::sim {

void applySensorEffects(cv::Mat& image, double blur_sigma, double noise_sigma,
                        std::uint64_t noise_seed) {
  if (blur_sigma > 0) cv::GaussianBlur(image, image, {0, 0}, blur_sigma);
  if (noise_sigma > 0) {
    cv::Mat noise(image.size(), CV_16SC(image.channels()));
    cv::RNG rng(noise_seed);
    rng.fill(noise, cv::RNG::NORMAL, 0, noise_sigma);
    cv::add(image, noise, image, cv::noArray(), image.type());
  }
}

std::uint64_t frameNoiseSeed(unsigned sim_seed, std::uint64_t sequence, int eye) {
  // splitmix64: cheap and well mixed.
  std::uint64_t z = (static_cast<std::uint64_t>(sim_seed) << 32) ^ (sequence * 2 + static_cast<std::uint64_t>(eye));
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

}  // namespace vergence::sim

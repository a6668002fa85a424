// Blur and banked Gaussian noise for the simulated sensor.
#include "vergence/sim/sensor_effects.hpp"

#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace vergence::sim {

namespace {

// splitmix64: cheap and well mixed, so neighbouring frames land far apart in the bank.
std::uint64_t mix(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

}  // namespace

SensorEffects::SensorEffects(cv::Size size, double blur_sigma, double noise_sigma, unsigned seed)
    : blur_sigma_(blur_sigma), noise_sigma_(noise_sigma), seed_(seed) {
  if (noise_sigma_ > 0) {
    bank_.create(size.height * 2, size.width * 2, CV_16SC3);
    cv::RNG rng(mix(seed));
    rng.fill(bank_, cv::RNG::NORMAL, 0, noise_sigma_);
  }
}

void SensorEffects::apply(cv::Mat& image, std::uint64_t frame, int eye) const {
  if (blur_sigma_ > 0) cv::GaussianBlur(image, image, {0, 0}, blur_sigma_);
  if (bank_.empty()) return;
  if (image.type() != CV_8UC3 || image.cols * 2 != bank_.cols || image.rows * 2 != bank_.rows) {
    throw std::invalid_argument("SensorEffects: frame size or type differs from the bank's");
  }
  const std::uint64_t pick = mix(mix(seed_) ^ (frame * 2 + static_cast<std::uint64_t>(eye)));
  const int x = static_cast<int>(pick % static_cast<std::uint64_t>(image.cols));
  const int y = static_cast<int>((pick >> 32) % static_cast<std::uint64_t>(image.rows));
  cv::add(image, bank_(cv::Rect(x, y, image.cols, image.rows)), image, cv::noArray(), CV_8U);
}

}  // namespace vergence::sim

// The named error profiles (ideal, seed-like) and the physical joint mapping they imply.
#include "vergence/sim/error_profile.hpp"

#include <random>
#include <stdexcept>

namespace vergence::sim {

namespace {

// Uniform in [-limit, limit] from the raw engine output, which the standard fixes exactly
// (std::uniform_real_distribution does not), so a seed means the same head everywhere.
double symmetric(std::mt19937& rng, double limit) {
  const double unit = static_cast<double>(rng()) / 4294967296.0;
  return (2.0 * unit - 1.0) * limit;
}

// The seed's head as the issue describes it: HXT900 deadband of 4 us, neutral and scale
// slightly off, webcam FoV off by up to 2 degrees, a little sensor noise and softness.
constexpr double kSeedFovErrorDeg = 2.0;
constexpr double kSeedNeutralErrorDeg = 0.5;
constexpr double kSeedScaleError = 0.02;
constexpr double kSeedNoiseSigma = 2.0;
constexpr double kSeedBlurSigma = 0.7;

ErrorProfile seedLike(const Config& config) {
  ErrorProfile p;
  p.name = "seed-like";
  std::mt19937 rng(config.sim.seed);
  for (double& e : p.hfov_error_deg) e = symmetric(rng, kSeedFovErrorDeg);
  for (double& e : p.neutral_offset_deg) e = symmetric(rng, kSeedNeutralErrorDeg);
  for (double& e : p.scale_error) e = symmetric(rng, kSeedScaleError);
  for (Joint joint : kAllJoints) {
    p.deadband_qus[static_cast<int>(joint)] = config.servos.joint(joint).deadband_qus;
  }
  p.noise_sigma = kSeedNoiseSigma;
  p.blur_sigma = kSeedBlurSigma;
  return p;
}

}  // namespace

ErrorProfile ErrorProfile::fromConfig(const Config& config) {
  ErrorProfile p;
  if (config.sim.profile == "seed-like") {
    p = seedLike(config);
  } else if (config.sim.profile != "ideal") {
    throw std::invalid_argument("sim.profile: unknown profile \"" + config.sim.profile +
                                "\" (ideal, seed-like)");
  }
  if (config.sim.noise_sigma) p.noise_sigma = *config.sim.noise_sigma;
  if (config.sim.blur_sigma) p.blur_sigma = *config.sim.blur_sigma;
  p.latency_frames = config.sim.latency_frames;
  p.latency_ms = config.sim.latency_ms;
  return p;
}

double ErrorProfile::trueHfovDeg(double configured_hfov_deg, geometry::Eye eye) const {
  return configured_hfov_deg + hfov_error_deg[static_cast<int>(eye)];
}

double ErrorProfile::physicalAngle(const JointConfig& nominal, Joint joint, double horn_qus) const {
  const int j = static_cast<int>(joint);
  const double true_qus_per_degree = nominal.qus_per_degree * (1.0 + scale_error[j]);
  return nominal.direction * (horn_qus - nominal.neutral_qus) / true_qus_per_degree +
         neutral_offset_deg[j];
}

geometry::HeadAngles ErrorProfile::physicalAngles(
    const ServosConfig& servos, const std::array<double, 4>& horn_qus_by_joint) const {
  const auto angle = [&](Joint joint) {
    return physicalAngle(servos.joint(joint), joint, horn_qus_by_joint[static_cast<int>(joint)]);
  };
  return {angle(Joint::Pan), angle(Joint::Tilt), angle(Joint::Left), angle(Joint::Right)};
}

}  // namespace vergence::sim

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
// A webcam's principal point is rarely within a few pixels of the centre, and its lens bends
// lines a little; a ruler reading of where the optical centre sits is good to a few mm.
constexpr double kSeedPrincipalPointPx = 8.0;
constexpr double kSeedK1 = 0.06;
constexpr double kSeedK2 = 0.03;
constexpr double kSeedAheadErrorMm = 2.0;
constexpr double kSeedDeadbandFactor = 1.125;
constexpr double kSeedDeadbandSpread = 0.375;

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
  // Drawn after the others, so a seed keeps the FoV, neutral and scale errors it always had.
  for (cv::Point2d& o : p.principal_point_offset_px) {
    o.x = symmetric(rng, kSeedPrincipalPointPx);
    o.y = symmetric(rng, kSeedPrincipalPointPx);
  }
  for (auto& k : p.radial_k) {
    k[0] = symmetric(rng, kSeedK1);
    k[1] = symmetric(rng, kSeedK2);
  }
  p.optical_centre_ahead_error_mm = symmetric(rng, kSeedAheadErrorMm);
  // A horn's deadband is rarely its datasheet's: drawn last, from three quarters of the
  // configured width to 1.5 times it, so that the loop cannot rely on knowing it.
  for (double& d : p.deadband_qus) d *= kSeedDeadbandFactor + symmetric(rng, kSeedDeadbandSpread);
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

geometry::CameraModel ErrorProfile::trueCamera(const CamerasConfig& cameras,
                                              geometry::Eye eye) const {
  const int e = static_cast<int>(eye);
  const geometry::CameraModel pinhole =
      geometry::CameraModel::fromFov(cameras.width, cameras.height, trueHfovDeg(cameras.hfov_deg, eye));
  CameraCalibration c;
  c.fx = pinhole.fx();
  c.fy = pinhole.fy();
  c.cx = pinhole.cx() + principal_point_offset_px[e].x;
  c.cy = pinhole.cy() + principal_point_offset_px[e].y;
  if (radial_k[e][0] != 0 || radial_k[e][1] != 0) c.distortion = {radial_k[e][0], radial_k[e][1], 0, 0};
  return geometry::CameraModel::fromCalibration(cameras.width, cameras.height, c);
}

double ErrorProfile::trueOpticalCentreAheadMm(const RigConfig& rig) const {
  return rig.optical_centre_ahead_mm + optical_centre_ahead_error_mm;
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

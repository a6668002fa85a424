// The simulated head's error profiles: ideal is exact, seed-like stays within the issue's
// bounds, both are deterministic in sim.seed, and the physical mapping uses the true values.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "vergence/sim/error_profile.hpp"

namespace vergence::sim {
namespace {

Config withProfile(const std::string& name, unsigned seed = 1) {
  Config config;
  config.servos = defaultServos();
  config.sim.profile = name;
  config.sim.seed = seed;
  return config;
}

TEST(SimErrorProfile, IdealHasNoErrors) {
  const ErrorProfile p = ErrorProfile::fromConfig(withProfile("ideal"));
  EXPECT_EQ(p.name, "ideal");
  for (double e : p.hfov_error_deg) EXPECT_EQ(e, 0);
  for (double e : p.neutral_offset_deg) EXPECT_EQ(e, 0);
  for (double e : p.scale_error) EXPECT_EQ(e, 0);
  for (double e : p.deadband_qus) EXPECT_EQ(e, 0);
  EXPECT_EQ(p.noise_sigma, 0);
  EXPECT_EQ(p.blur_sigma, 0);
}

TEST(SimErrorProfile, SeedLikeStaysWithinTheIssuesBoundsAndIsNotZero) {
  double total = 0;
  for (unsigned seed = 1; seed <= 50; ++seed) {
    const ErrorProfile p = ErrorProfile::fromConfig(withProfile("seed-like", seed));
    for (double e : p.hfov_error_deg) EXPECT_LE(std::abs(e), 2.0);
    for (double e : p.neutral_offset_deg) EXPECT_LE(std::abs(e), 0.5);
    for (double e : p.scale_error) EXPECT_LE(std::abs(e), 0.02);
    // The configured 16 qus (4 us) is not what the horns have: 12 to 24 qus.
    for (double e : p.deadband_qus) {
      EXPECT_GE(e, 0.75 * 16);
      EXPECT_LE(e, 1.5 * 16);
    }
    EXPECT_GT(p.noise_sigma, 0);
    EXPECT_GT(p.blur_sigma, 0);
    total += std::abs(p.hfov_error_deg[0]) + std::abs(p.neutral_offset_deg[2]) +
             std::abs(p.scale_error[3]) + std::abs(p.deadband_qus[2] - 16) / 16;
  }
  EXPECT_GT(total, 50 * 0.3);  // the errors are really drawn, not all near zero
}

TEST(SimErrorProfile, SameSeedSameHeadOtherSeedOtherHead) {
  const ErrorProfile a = ErrorProfile::fromConfig(withProfile("seed-like", 7));
  const ErrorProfile b = ErrorProfile::fromConfig(withProfile("seed-like", 7));
  const ErrorProfile c = ErrorProfile::fromConfig(withProfile("seed-like", 8));
  EXPECT_EQ(a.hfov_error_deg, b.hfov_error_deg);
  EXPECT_EQ(a.neutral_offset_deg, b.neutral_offset_deg);
  EXPECT_EQ(a.scale_error, b.scale_error);
  EXPECT_NE(a.hfov_error_deg, c.hfov_error_deg);
  EXPECT_NE(a.neutral_offset_deg, c.neutral_offset_deg);
}

TEST(SimErrorProfile, OverridesAndLatencyComeFromTheConfig) {
  Config config = withProfile("ideal");
  config.sim.noise_sigma = 3.5;
  config.sim.blur_sigma = 1.25;
  config.sim.latency_frames = 2;
  const ErrorProfile p = ErrorProfile::fromConfig(config);
  EXPECT_EQ(p.noise_sigma, 3.5);
  EXPECT_EQ(p.blur_sigma, 1.25);
  EXPECT_EQ(p.latency_frames, 2);
  config.sim.profile = "seed-like";
  config.sim.noise_sigma = 0.0;
  EXPECT_EQ(ErrorProfile::fromConfig(config).noise_sigma, 0);
}

TEST(SimErrorProfile, UnknownProfileNamesTheKey) {
  try {
    ErrorProfile::fromConfig(withProfile("realistic"));
    FAIL() << "accepted an unknown profile";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sim.profile"), std::string::npos);
  }
}

TEST(SimErrorProfile, PhysicalAngleUsesTrueNeutralAndScale) {
  ErrorProfile p;
  p.neutral_offset_deg[static_cast<int>(Joint::Left)] = 0.4;
  p.scale_error[static_cast<int>(Joint::Left)] = 0.02;
  const JointConfig left = defaultServos().joint(Joint::Left);  // direction -1
  EXPECT_DOUBLE_EQ(p.physicalAngle(left, Joint::Left, left.neutral_qus), 0.4);
  // 448 qus is 10 degrees nominally; the true scale is 2 % more qus per degree.
  EXPECT_NEAR(p.physicalAngle(left, Joint::Left, left.neutral_qus - 448), 10.0 / 1.02 + 0.4, 1e-12);
  const JointConfig pan = defaultServos().joint(Joint::Pan);
  EXPECT_NEAR(p.physicalAngle(pan, Joint::Pan, pan.neutral_qus + 448), 10.0, 1e-12);
}

TEST(SimErrorProfile, TrueFovPerEye) {
  ErrorProfile p;
  p.hfov_error_deg = {1.5, -0.75};
  EXPECT_DOUBLE_EQ(p.trueHfovDeg(75, geometry::Eye::Left), 76.5);
  EXPECT_DOUBLE_EQ(p.trueHfovDeg(75, geometry::Eye::Right), 74.25);
}

}  // namespace
}  // namespace vergence::sim

// Speed and acceleration limits in degrees to the Maestro's units, and the target encoding the
// real and simulated controllers share (clamping, one command per model).
#include <gtest/gtest.h>

#include "vergence/maestro/protocol.hpp"
#include "vergence/maestro/target_encoding.hpp"
#include "vergence/maestro/units.hpp"

namespace vergence::maestro {
namespace {

TEST(MaestroUnits, Speed) {
  // 100 deg/s * 44.8 qus/deg = 4480 qus/s = 44.8 qus per 10 ms -> 45.
  EXPECT_EQ(speedUnits(100, 44.8), 45);
  EXPECT_EQ(speedUnits(0, 44.8), 0);     // unlimited
  EXPECT_EQ(speedUnits(0.01, 44.8), 1);  // a limit never becomes "unlimited"
  EXPECT_EQ(speedUnits(1e9, 44.8), 16383);
  EXPECT_DOUBLE_EQ(speedQusPerSecond(140), 14000.0);  // the guide: 140 = 3.5 us/ms
}

TEST(MaestroUnits, Acceleration) {
  // 1000 deg/s^2 * 44.8 = 44800 qus/s^2; one unit is 1 qus / 10 ms / 80 ms = 1250 qus/s^2.
  EXPECT_EQ(accelerationUnits(1000, 44.8), 36);
  EXPECT_EQ(accelerationUnits(0, 44.8), 0);
  EXPECT_EQ(accelerationUnits(1, 44.8), 1);      // clamped up to 1
  EXPECT_EQ(accelerationUnits(1e6, 44.8), 255);  // clamped down to 255
  EXPECT_DOUBLE_EQ(accelerationQusPerSecond2(4), 5000.0);
}

ServosConfig seedServos() {
  ServosConfig config;
  for (Joint joint : kAllJoints) config.joint(joint).channel = static_cast<int>(joint);
  return config;
}

TEST(MaestroTargetEncoding, ClampsToTheJointsLimitsAndLetsOffPass) {
  ServosConfig config = seedServos();
  config.joint(Joint::Left).min_qus = 5000;
  const auto clamped = clampTargets(config, {100, 9000, 4000, 0});
  EXPECT_EQ(clamped, (rig::JointPositions{3968, 8000, 5000, 0}));
}

TEST(MaestroTargetEncoding, MicroMaestroGetsOneSetTargetPerServo) {
  const ServosConfig config = seedServos();
  const Bytes bytes = encodeTargets(config, {6000, 6000, 6000, 6000});
  EXPECT_EQ(bytes, (Bytes{0x84, 0, 0x70, 0x2E, 0x84, 1, 0x70, 0x2E, 0x84, 2, 0x70, 0x2E, 0x84, 3,
                          0x70, 0x2E}));
}

TEST(MaestroTargetEncoding, MiniMaestroGroupsContiguousChannelsOnly) {
  ServosConfig config = seedServos();
  config.model = MaestroModel::Mini12;
  config.joint(Joint::Right).channel = 5;  // channels 0, 1, 2 contiguous; 5 alone
  const Bytes bytes = encodeTargets(config, {6000, 6000, 6000, 8000});
  EXPECT_EQ(bytes, (Bytes{0x9F, 3, 0, 0x70, 0x2E, 0x70, 0x2E, 0x70, 0x2E, 0x84, 5, 0x40, 0x3E}));
}

TEST(MaestroTargetEncoding, ChannelOrderNotJointOrder) {
  ServosConfig config = seedServos();
  config.model = MaestroModel::Mini18;
  config.joint(Joint::Pan).channel = 3;
  config.joint(Joint::Right).channel = 0;  // pan and right swapped
  const Bytes bytes = encodeTargets(config, {4000, 5000, 6000, 7000});
  // channel 0 = right 7000, 1 = tilt 5000, 2 = left 6000, 3 = pan 4000
  EXPECT_EQ(bytes, (Bytes{0x9F, 4, 0, 0x58, 0x36, 0x08, 0x27, 0x70, 0x2E, 0x20, 0x1F}));
}

TEST(MaestroTargetEncoding, LimitsAtOpen) {
  ServosConfig config = seedServos();
  config.joint(Joint::Tilt).speed_deg_s = 100;
  config.joint(Joint::Tilt).accel_deg_s2 = 1000;
  const Bytes bytes = encodeLimits(config);
  ASSERT_EQ(bytes.size(), 4u * 8u);
  EXPECT_EQ(Bytes(bytes.begin(), bytes.begin() + 8), (Bytes{0x87, 0, 0, 0, 0x89, 0, 0, 0}));
  EXPECT_EQ(Bytes(bytes.begin() + 8, bytes.begin() + 16), (Bytes{0x87, 1, 45, 0, 0x89, 1, 36, 0}));
}

}  // namespace
}  // namespace vergence::maestro

// The servo motion model: travel times under the servo's slew and the Maestro's ramps, and
// which exposures count as settled.
#include <gtest/gtest.h>

#include "vergence/control/settle_model.hpp"

namespace vergence::control {
namespace {

TEST(SettleModel, SlewRateSetsTheTravelTime) {
  JointConfig joint;  // 500 deg/s, no Maestro limits
  // 60 degrees: the HXT900's 0.12 s, plus one 10 ms Maestro update.
  EXPECT_NEAR(SettleModel::travelTimeS(joint, 60 * 44.8), 0.13, 1e-9);
  EXPECT_DOUBLE_EQ(SettleModel::travelTimeS(joint, 0), 0);
}

TEST(SettleModel, MaestroSpeedAndAccelerationSlowItDown) {
  JointConfig joint;
  joint.speed_deg_s = 100;
  EXPECT_NEAR(SettleModel::travelTimeS(joint, 30 * 44.8), 0.31, 1e-9);
  joint.accel_deg_s2 = 1000;
  // Trapezoid: 30 deg at 100 deg/s with 1000 deg/s^2 ramps: 0.3 + 0.1 s.
  EXPECT_NEAR(SettleModel::travelTimeS(joint, 30 * 44.8), 0.41, 1e-9);
  joint.speed_deg_s = 0;
  // Triangle: 2 sqrt(10 / 1000) = 0.2 s.
  EXPECT_NEAR(SettleModel::travelTimeS(joint, 10 * 44.8), 0.21, 1e-9);
}

TEST(SettleModel, FramesBeforeArrivalAreNotSettled) {
  ServosConfig servos = defaultServos();
  SettleModel model(servos, 0.04);
  rig::JointPositions p{5984, 5984, 5984, 5984};
  model.reset(p, 10.0);
  EXPECT_TRUE(model.settledAt(10.0));
  p[2] += static_cast<int>(20 * 44.8);  // 20 degrees on the left eye: 40 ms + 10 ms + margin
  model.commanded(p, 10.0);
  EXPECT_NEAR(model.arrivalTime(), 10.09, 1e-3);
  EXPECT_FALSE(model.settledAt(10.05));
  EXPECT_TRUE(model.settledAt(10.1));
}

TEST(SettleModel, AMoveFromMidwayStartsWhereTheHornIs) {
  ServosConfig servos = defaultServos();
  SettleModel model(servos, 0.0);
  rig::JointPositions p{5984, 5984, 5984, 5984};
  model.reset(p, 0.0);
  p[0] = 5984 + 2240;  // 50 degrees: 0.11 s
  model.commanded(p, 0.0);
  EXPECT_NEAR(model.positionAt(Joint::Pan, 0.055), 5984 + 1120, 1);
  p[0] = 5984;  // back at once: half the way (25 degrees) to go
  model.commanded(p, 0.055);
  EXPECT_NEAR(model.arrivalTime(), 0.055 + 0.05 + 0.01, 1e-3);  // 25 degrees left
}

}  // namespace
}  // namespace vergence::control

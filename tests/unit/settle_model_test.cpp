// The servo motion model: travel times under the servo's slew and the Maestro's ramps, and
// which exposures count as settled.
#include <gtest/gtest.h>

#include <cmath>

#include "vergence/control/settle_model.hpp"
#include "vergence/maestro/units.hpp"
#include "vergence/sim/servo_physics.hpp"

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
  p[0] = 5984 + 2240;  // 50 degrees at 500 deg/s: 0.1 s of slew
  model.commanded(p, 0.0);
  EXPECT_NEAR(model.positionAt(Joint::Pan, 0.05), 5984 + 1120, 1);
  p[0] = 5984;  // back at once: half the way (25 degrees) to go
  model.commanded(p, 0.05);
  EXPECT_NEAR(model.arrivalTime(), 0.05 + 0.05 + 0.01, 1e-3);
  EXPECT_NEAR(model.positionAt(Joint::Pan, 0.075), 5984 + 560, 1);
}

TEST(SettleModel, FramesFromBeforeTheLatestMovesArePlacedOnTheirOwnMove) {
  ServosConfig servos = defaultServos();
  SettleModel model(servos, 0.04);
  rig::JointPositions p{5984, 5984, 5984, 5984};
  model.reset(p, 0.0);
  p[2] += 448;  // 10 degrees at t = 1
  model.commanded(p, 1.0);
  p[2] += 448;  // 10 more at t = 2
  model.commanded(p, 2.0);
  // A frame exposed at 1.5 s (a late camera) saw the first move done, the second not begun.
  EXPECT_NEAR(model.positionAt(Joint::Left, 1.5), 5984 + 448, 1e-9);
  EXPECT_NEAR(model.positionAt(Joint::Left, 0.5), 5984, 1e-9);
  EXPECT_TRUE(model.restingOver(1.2, 1.9));
  EXPECT_FALSE(model.restingOver(1.9, 2.01));
  EXPECT_FALSE(model.restingOver(2.05, 2.06));  // within the settle margin
  EXPECT_NEAR(model.spreadQus(Joint::Left, 0.9, 2.5), 896, 1e-9);
  EXPECT_NEAR(model.spreadQus(Joint::Left, 1.005, 1.015), 0.010 * 500 * 44.8, 1e-6);
  EXPECT_NEAR(model.speedAt(Joint::Left, 1.01), 500 * 44.8, 1);
  EXPECT_NEAR(model.speedAt(Joint::Left, 1.5), 0, 1e-9);
}

// The model against the simulated servo (the Maestro's ramps in 10 ms updates, the horn's
// slew): the horn stays within the model's timing jitter of where the model puts it.
void expectModelFollowsPhysics(double speed_deg_s, double accel_deg_s2, double degrees) {
  ServosConfig servos = defaultServos();
  JointConfig& joint = servos.joint(Joint::Pan);
  joint.speed_deg_s = speed_deg_s;
  joint.accel_deg_s2 = accel_deg_s2;
  joint.deadband_qus = 0;
  sim::ServoPhysicsParams params;
  params.qus_per_degree = joint.qus_per_degree;
  params.slew_deg_s = joint.servo_speed_deg_s;
  sim::ServoPhysics physics(params, 0.0);
  physics.setSpeed(maestro::speedUnits(joint.speed_deg_s, joint.qus_per_degree));
  physics.setAcceleration(maestro::accelerationUnits(joint.accel_deg_s2, joint.qus_per_degree));
  SettleModel model(servos, 0.0);
  rig::JointPositions p{5984, 5984, 5984, 5984};
  model.reset(p, 0.0);
  const int target = 5984 + static_cast<int>(std::lround(degrees * joint.qus_per_degree));
  physics.advanceTo(0.0123);
  physics.setTarget(target);
  p[0] = target;
  model.commanded(p, 0.0123);
  double worst = 0;
  for (double t = 0.0123; t < model.arrivalTime() + 0.05; t += 0.001) {
    physics.advanceTo(t);
    const double error = std::abs(physics.horn() - model.positionAt(Joint::Pan, t));
    const double allowed =
        model.spreadQus(Joint::Pan, t - SettleModel::kTimingJitterS, t + SettleModel::kTimingJitterS) + 2;
    worst = std::max(worst, error / allowed);
  }
  EXPECT_LE(worst, 1.0) << speed_deg_s << " deg/s, " << accel_deg_s2 << " deg/s2, " << degrees
                        << " deg";
  EXPECT_GE(model.arrivalTime() + 1e-9, 0.0123);
  physics.advanceTo(model.arrivalTime());
  EXPECT_FALSE(physics.hornMoving());
  EXPECT_FALSE(physics.pulseMoving());
}

TEST(SettleModel, FollowsTheSimulatedServo) {
  expectModelFollowsPhysics(0, 0, 20);      // the pulse jumps, the horn slews
  expectModelFollowsPhysics(0, 0, 1.5);
  expectModelFollowsPhysics(100, 0, 20);    // the Maestro's speed limit
  expectModelFollowsPhysics(100, 1000, 30); // and its acceleration: a trapezoid
  expectModelFollowsPhysics(0, 800, 10);    // a triangle
}

}  // namespace
}  // namespace vergence::control

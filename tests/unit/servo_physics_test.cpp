// Servo slew, deadband and the Maestro's speed / acceleration ramps, all in simulated time.
#include "vergence/sim/servo_physics.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "vergence/maestro/units.hpp"

namespace vergence::sim {
namespace {

constexpr double kStep = 0.001;  // the tests' time step, seconds

ServoPhysicsParams hxt900(double deadband_qus = 0) {
  ServoPhysicsParams params;
  params.deadband_qus = deadband_qus;
  return params;
}

// Steps until the horn has reached `goal`; the time that took, to within one step.
double timeToReach(ServoPhysics& servo, double goal, double limit_s = 10) {
  const double start = servo.time();
  while (std::abs(servo.horn() - goal) > 1e-6 && servo.time() - start < limit_s)
    servo.advance(kStep);
  return servo.time() - start;
}

TEST(ServoPhysics, SixtyDegreesTakesPointTwelveSeconds) {
  ServoPhysics servo(hxt900());
  const int start = servo.pulse();
  const int target = start + static_cast<int>(std::lround(60 * 44.8));  // 2688 qus
  servo.setTarget(target);
  EXPECT_EQ(servo.pulse(), target);  // no speed limit: the pulse jumps
  const double t = timeToReach(servo, target);
  EXPECT_NEAR(t, 0.12, kStep);
  EXPECT_FALSE(servo.hornMoving());
  EXPECT_DOUBLE_EQ(servo.horn(), target);
}

TEST(ServoPhysics, HornMovesAtTheSlewRateMidway) {
  ServoPhysics servo(hxt900());
  servo.setTarget(8000);
  servo.advanceTo(0.05);
  EXPECT_NEAR(servo.horn(), 5984 + 500 * 44.8 * 0.05, 1e-6);
  EXPECT_TRUE(servo.hornMoving());
  EXPECT_EQ(servo.pulse(), 8000);  // Get Position would say 8000 while the horn is halfway
}

TEST(ServoPhysics, SlewFollowsTheConfiguredRate) {
  ServoPhysicsParams params = hxt900();
  params.slew_deg_s = 250;
  ServoPhysics servo(params);
  servo.setTarget(5984 + 2688);
  EXPECT_NEAR(timeToReach(servo, 5984 + 2688), 0.24, kStep);
}

TEST(ServoPhysics, SmallChangeInsideTheDeadbandDoesNotMoveTheHorn) {
  ServoPhysics servo(hxt900(16));  // seed-like: 4 us = 16 qus total width
  servo.setTarget(5984 + 6);       // less than half the width from where it rests
  servo.advance(0.5);
  EXPECT_DOUBLE_EQ(servo.horn(), 5984);
  servo.setTarget(5984 - 8);  // exactly half: still ignored
  servo.advance(0.5);
  EXPECT_DOUBLE_EQ(servo.horn(), 5984);
  EXPECT_FALSE(servo.hornMoving());
}

TEST(ServoPhysics, HornStopsAtTheDeadbandEdgeAndTenQusBackIsIgnored) {
  ServoPhysics servo(hxt900(16));
  servo.setTarget(7000);
  servo.advance(0.5);
  EXPECT_DOUBLE_EQ(servo.horn(), 7000 - 8);  // came from below, rests half a width short
  servo.setTarget(7000 - 10);                // a 10 qus change back: still inside the band
  servo.advance(0.5);
  EXPECT_DOUBLE_EQ(servo.horn(), 7000 - 8);
  servo.setTarget(7000 + 10);  // 18 qus ahead of the horn: it moves
  servo.advance(0.5);
  EXPECT_DOUBLE_EQ(servo.horn(), 7000 + 2);
}

TEST(ServoPhysics, DeadbandZeroTracksExactly) {
  ServoPhysics servo(hxt900(0));
  servo.setTarget(5985);
  servo.advance(0.01);
  EXPECT_DOUBLE_EQ(servo.horn(), 5985);
}

TEST(ServoPhysics, SpeedLimitRampsAsTheGuideDocuments) {
  // Speed 140 = 140 qus per 10 ms (3.5 us/ms): 4000 qus takes 29 updates (28 * 140 = 3920).
  ServoPhysics servo(hxt900());
  servo.setSpeed(140);
  servo.setTarget(5984 - 2000);    // 3984
  EXPECT_EQ(servo.pulse(), 5984);  // the pulse waits for the next 10 ms update
  servo.advanceTo(0.0105);
  EXPECT_EQ(servo.pulse(), 5984 - 140);
  servo.advanceTo(0.0505);
  EXPECT_EQ(servo.pulse(), 5984 - 5 * 140);
  EXPECT_TRUE(servo.pulseMoving());
  servo.setTarget(5984 + 2000);  // reverse: without acceleration the ramp turns at once
  servo.advanceTo(0.0605);
  EXPECT_EQ(servo.pulse(), 5984 - 4 * 140);
  servo.advanceTo(0.1805);  // 12 more updates from -560: 28 * 140 = 3920 < 4000 + 560
  EXPECT_EQ(servo.pulse(), 5984 - 560 + 12 * 140);
  servo.advanceTo(0.5);
  EXPECT_EQ(servo.pulse(), 7984);
  EXPECT_FALSE(servo.pulseMoving());
}

TEST(ServoPhysics, SpeedLimitedPulseDragsTheHornAlong) {
  ServoPhysics servo(hxt900());
  servo.setSpeed(10);  // 1000 qus/s, slower than the horn's 22400 qus/s
  servo.setTarget(5984 + 1000);
  servo.advanceTo(0.5005);
  EXPECT_EQ(servo.pulse(), 5984 + 500);
  EXPECT_NEAR(servo.horn(), servo.pulse(), 1e-9);  // caught up within each update
  EXPECT_NEAR(timeToReach(servo, 5984 + 1000), 0.5, 0.011);
}

TEST(ServoPhysics, AccelerationRampsUpAndDownAgain) {
  // Acceleration 4: 4 qus per 10 ms per 80 ms = 5000 qus/s^2; 2000 qus from rest with a
  // symmetric ramp takes 2 * sqrt(2000 / 5000) = 1.265 s, give or take an update or two.
  ServoPhysics servo(hxt900());
  servo.setAcceleration(4);
  servo.setTarget(5984 + 2000);
  servo.advanceTo(0.1005);  // ten updates: v_k = k / 2 qus per update, sum = 27.5
  EXPECT_NEAR(servo.pulse(), 5984 + 27.5, 0.5);
  double t = 0;
  while (servo.pulseMoving() && t < 5) {
    servo.advance(ServoPhysics::kUpdatePeriodS);
    t = servo.time();
  }
  EXPECT_NEAR(t, 2 * std::sqrt(2000 / maestro::accelerationQusPerSecond2(4)), 0.03);
  EXPECT_EQ(servo.pulse(), 5984 + 2000);
}

TEST(ServoPhysics, OffStopsThePulseAndTheHornStaysLimp) {
  ServoPhysics servo(hxt900());
  servo.setTarget(7000);
  servo.advance(0.03);
  const double where = servo.horn();
  servo.setTarget(0);
  EXPECT_EQ(servo.pulse(), 0);
  servo.advance(1);
  EXPECT_DOUBLE_EQ(servo.horn(), where);
  servo.setSpeed(1);
  servo.setTarget(6000);  // out of off the pulse starts at the target, no ramp
  EXPECT_EQ(servo.pulse(), 6000);
}

TEST(ServoPhysics, DeterministicWhateverTheQueryPattern) {
  ServoPhysics coarse(hxt900(16)), fine(hxt900(16));
  for (ServoPhysics* s : {&coarse, &fine}) {
    s->setSpeed(50);
    s->setAcceleration(3);
    s->setTarget(7500);
  }
  coarse.advanceTo(0.7005);  // between updates, so rounding cannot decide which side of one
  for (int i = 1; i <= 700; ++i) fine.advanceTo(i * 0.001);
  fine.advanceTo(0.7005);
  EXPECT_EQ(coarse.pulse(), fine.pulse());
  EXPECT_NEAR(coarse.horn(), fine.horn(), 1e-6);
}

TEST(ServoPhysics, LongIdleJumpIsCheapAndTimeNeverRunsBack) {
  ServoPhysics servo(hxt900());
  servo.advanceTo(1e7);  // settled: no ten-millisecond loop over a hundred days
  servo.setSpeed(100);
  servo.setTarget(6984);
  servo.advanceTo(1e7 + 0.0105);
  EXPECT_EQ(servo.pulse(), 6084);
  servo.advanceTo(5);  // ignored
  EXPECT_DOUBLE_EQ(servo.time(), 1e7 + 0.0105);
}

}  // namespace
}  // namespace vergence::sim

// From angles to servo targets: clamping, and the deadband policies.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "vergence/control/move_planner.hpp"
#include "vergence/geometry/joint_mapping.hpp"

namespace vergence::control {
namespace {

ControlContext contextOf(const ServosConfig& servos,
                         const geometry::HeadCalibration& calibration = {}) {
  Config config;
  config.servos = servos;
  return ControlContext::fromConfig(config, 0, 0, calibration);
}

ControlCommand commandFor(const ServosConfig& servos, rig::JointPositions p, MovePolicy policy) {
  ControlCommand command;
  command.angles = contextOf(servos).anglesOf(p);
  command.policy = {policy, policy, policy, policy};
  return command;
}

TEST(MovePlanner, LargeMovesGoStraightThere) {
  const ServosConfig servos = defaultServos();
  const rig::JointPositions now{5984, 5984, 5984, 5984};
  const auto plan = planMove(contextOf(servos), now, commandFor(servos, {6100, 5900, 6400, 6500},
                                                     MovePolicy::Decisive), {0, 0, 1, 1});
  EXPECT_EQ(plan.now, (rig::JointPositions{6100, 5900, 6400, 6500}));
  EXPECT_FALSE(plan.then);
  EXPECT_FALSE(plan.below_deadband[2]);
}

TEST(MovePlanner, DecisiveSmallNeckMoveOvershootsAndReturnsBothAboveTheDeadband) {
  const ServosConfig servos = defaultServos();
  const rig::JointPositions now{5984, 6000, 5984, 5984};
  const auto plan = planMove(contextOf(servos), now, commandFor(servos, {5984, 6007, 5984, 5984},
                                                                MovePolicy::Decisive));
  ASSERT_TRUE(plan.then);
  const double deadband = servos.joint(Joint::Tilt).deadband_qus;
  EXPECT_GT(std::abs(plan.now[1] - now[1]), deadband);
  EXPECT_GT(std::abs((*plan.then)[1] - plan.now[1]), deadband);
  EXPECT_EQ((*plan.then)[1], 6007);
  EXPECT_FALSE(plan.below_deadband[1]);
  EXPECT_FALSE(plan.moved[0]);
}

// A horn lags its pulse by half the deadband on the side it came from: a step back by the
// whole deadband only crosses that lag and moves nothing, so it is swallowed (held, or
// overshot and returned); onward, any step moves it by as much.
TEST(MovePlanner, ANeckStepBackByTheDeadbandIsSmallOnwardItIsNot) {
  const ServosConfig servos = defaultServos();
  const int deadband = static_cast<int>(servos.joint(Joint::Tilt).deadband_qus);
  const rig::JointPositions now{5984, 6039, 5984, 5984};
  const Approach came_up{0, 1, 1, 1};
  const auto back = planMove(contextOf(servos), now,
                             commandFor(servos, {5984, 6039 - deadband, 5984, 5984}, MovePolicy::Decisive),
                             came_up);
  ASSERT_TRUE(back.then);
  EXPECT_GT(std::abs(back.now[1] - now[1]), deadband);
  EXPECT_EQ((*back.then)[1], 6039 - deadband);
  EXPECT_EQ(back.approach[1], 1);  // it returns upward: the lag stays on the same side
  const auto held = planMove(contextOf(servos), now,
                             commandFor(servos, {5984, 6039 - deadband, 5984, 5984}, MovePolicy::HoldIfSmall),
                             came_up);
  EXPECT_TRUE(held.empty());
  const auto onward = planMove(contextOf(servos), now,
                               commandFor(servos, {5984, 6039 + deadband, 5984, 5984}, MovePolicy::Decisive),
                               came_up);
  EXPECT_FALSE(onward.then);
  EXPECT_EQ(onward.now[1], 6039 + deadband);
  EXPECT_EQ(onward.approach[1], 1);
  // A small step onward goes straight, decisive as it is: an overshoot and return would land
  // the horn on the far side of its pulse, a deadband further than asked.
  const auto small_onward = planMove(contextOf(servos), now,
                                     commandFor(servos, {5984, 6039 + 5, 5984, 5984}, MovePolicy::Decisive),
                                     came_up);
  EXPECT_FALSE(small_onward.then);
  EXPECT_EQ(small_onward.now[1], 6039 + 5);
  EXPECT_EQ(small_onward.approach[1], 1);
  EXPECT_FALSE(small_onward.below_deadband[1]);
  const auto down = planMove(contextOf(servos), now,
                             commandFor(servos, {5984, 6039 - 3 * deadband, 5984, 5984}, MovePolicy::Decisive),
                             came_up);
  EXPECT_FALSE(down.then);
  EXPECT_EQ(down.approach[1], -1);
}

TEST(MovePlanner, OvershootTurnsAroundAtALimit) {
  const ServosConfig servos = defaultServos();
  const int max = servos.joint(Joint::Tilt).max_qus;
  const rig::JointPositions now{5984, max - 8, 5984, 5984};
  const auto plan =
      planMove(contextOf(servos), now, commandFor(servos, {5984, max - 2, 5984, 5984}, MovePolicy::Decisive));
  ASSERT_TRUE(plan.then);
  EXPECT_LT(plan.now[1], now[1]);
  EXPECT_LE(plan.now[1], max);
  EXPECT_EQ((*plan.then)[1], max - 2);
}

// An eye comes to rest half its deadband short of its pulse on the side it came from: every
// arrival is from below, so that the rest error is one constant offset.
TEST(MovePlanner, AnEyeMovingDownGoesBelowFirstAndArrivesFromBelow) {
  const ServosConfig servos = defaultServos();
  const double deadband = servos.joint(Joint::Left).deadband_qus;
  const rig::JointPositions now{5984, 5984, 6400, 5984};
  const auto plan = planMove(contextOf(servos), now,
                             commandFor(servos, {5984, 5984, 6100, 5984}, MovePolicy::Decisive),
                             {0, 0, 1, 1});
  ASSERT_TRUE(plan.then);
  EXPECT_LT(plan.now[2], 6100 - deadband);
  EXPECT_EQ((*plan.then)[2], 6100);
  EXPECT_EQ(plan.approach[2], 1);
  EXPECT_EQ(plan.now[3], 5984);  // the other eye did not move
}

TEST(MovePlanner, AnEyeMovingUpGoesStraightThereEvenBelowTheDeadband) {
  const ServosConfig servos = defaultServos();
  const rig::JointPositions now{5984, 5984, 6000, 5984};
  for (MovePolicy policy : {MovePolicy::Decisive, MovePolicy::SendAsIs}) {
    const auto plan = planMove(contextOf(servos), now,
                               commandFor(servos, {5984, 5984, 6005, 5984}, policy), {0, 0, 1, 1});
    EXPECT_FALSE(plan.then);
    EXPECT_EQ(plan.now[2], 6005);
    EXPECT_EQ(plan.approach[2], 1);
  }
}

TEST(MovePlanner, AnEyeWhoseSideIsUnknownGoesBelowFirstForASmallRise) {
  const ServosConfig servos = defaultServos();
  const rig::JointPositions now{5984, 5984, 6000, 5984};
  const auto plan = planMove(contextOf(servos), now,
                             commandFor(servos, {5984, 5984, 6005, 5984}, MovePolicy::SendAsIs));
  ASSERT_TRUE(plan.then);
  EXPECT_LT(plan.now[2], 6005 - servos.joint(Joint::Left).deadband_qus);
  EXPECT_EQ(plan.approach[2], 1);
  // A large rise arrives from below by itself.
  const auto rise = planMove(contextOf(servos), now,
                             commandFor(servos, {5984, 5984, 6300, 5984}, MovePolicy::SendAsIs));
  EXPECT_FALSE(rise.then);
  EXPECT_EQ(rise.approach[2], 1);
}

TEST(MovePlanner, AnEyeAtItsLowerLimitArrivesFromAbove) {
  const ServosConfig servos = defaultServos();
  const int min = servos.joint(Joint::Right).min_qus;
  const rig::JointPositions now{5984, 5984, 5984, min + 200};
  const auto plan = planMove(contextOf(servos), now,
                             commandFor(servos, {5984, 5984, 5984, min + 3}, MovePolicy::Decisive),
                             {0, 0, 1, 1});
  EXPECT_FALSE(plan.then);
  EXPECT_EQ(plan.now[3], min + 3);
  EXPECT_EQ(plan.approach[3], -1);
}

TEST(MovePlanner, HoldIfSmallKeepsTheJointAndSaysSo) {
  const ServosConfig servos = defaultServos();
  const rig::JointPositions now{5984, 5984, 5984, 5984};
  const auto plan =
      planMove(contextOf(servos), now, commandFor(servos, {5990, 5984, 5984, 5984}, MovePolicy::HoldIfSmall));
  EXPECT_TRUE(plan.empty());
  EXPECT_TRUE(plan.below_deadband[0]);
}

TEST(MovePlanner, SendAsIsSendsSmallStepsAndFlagsThem) {
  const ServosConfig servos = defaultServos();
  const rig::JointPositions now{5984, 5984, 5984, 5984};
  const auto plan =
      planMove(contextOf(servos), now, commandFor(servos, {5987, 5984, 5984, 5984}, MovePolicy::SendAsIs));
  EXPECT_EQ(plan.now[0], 5987);
  EXPECT_TRUE(plan.below_deadband[0]);
}

TEST(MovePlanner, NeverOutsideTheLimits) {
  const ServosConfig servos = defaultServos();
  const rig::JointPositions now{5984, 5984, 5984, 5984};
  ControlCommand command;
  command.angles = {80, -70, 60, -100};
  const auto plan = planMove(contextOf(servos), now, command);
  for (Joint j : kAllJoints) {
    const int i = static_cast<int>(j);
    EXPECT_GE(plan.now[i], servos.joint(j).min_qus);
    EXPECT_LE(plan.now[i], servos.joint(j).max_qus);
    EXPECT_TRUE(plan.at_limit[i]);
  }
}

TEST(MovePlanner, ANonFiniteAngleHoldsItsJoint) {
  const ServosConfig servos = defaultServos();
  const rig::JointPositions now{5984, 5984, 6100, 5984};
  ControlCommand command;
  command.angles = contextOf(servos).anglesOf({6200, 5984, 6100, 5984});
  command.angles.left_deg = std::nan("");
  const auto plan = planMove(contextOf(servos), now, command);
  EXPECT_EQ(plan.now[2], 6100);
  EXPECT_EQ(plan.now[0], 6200);
}

TEST(MovePlanner, AnglesRoundTripThroughPositions) {
  const ServosConfig servos = defaultServos();
  const rig::JointPositions p{6100, 5800, 6500, 5400};
  ControlCommand command;
  command.angles = contextOf(servos).anglesOf(p);
  const auto plan = planMove(contextOf(servos), neutralPositions(servos), command);
  EXPECT_EQ(plan.then.value_or(plan.now), p);
}

// A calibrated joint is commanded in physical angles: the position that gives the wanted
// physical angle, not the nominal one.
TEST(MovePlanner, CalibratedJointsAreCommandedInPhysicalAngles) {
  const ServosConfig servos = defaultServos();
  geometry::HeadCalibration calibration;
  calibration.joints[2] = {0.5, 1.02};  // left eye: +0.5 deg at neutral, 2 % more per degree
  const ControlContext context = contextOf(servos, calibration);
  ControlCommand command;
  command.angles = context.anglesOf(neutralPositions(servos));
  EXPECT_NEAR(command.angles.left_deg, 0.5, 1e-12);
  command.angles.left_deg = 10.5;  // 10 physical degrees beyond neutral: 10 / 1.02 nominal
  const auto plan = planMove(context, neutralPositions(servos), command);
  const JointConfig& left = servos.joint(Joint::Left);
  const int target = plan.then.value_or(plan.now)[2];
  EXPECT_EQ(target, std::lround(left.neutral_qus + left.direction * 10.0 / 1.02 * left.qus_per_degree));
  EXPECT_NEAR(context.angleOf(Joint::Left, target), 10.5, 0.5 / left.qus_per_degree * 1.02);
}

}  // namespace
}  // namespace vergence::control

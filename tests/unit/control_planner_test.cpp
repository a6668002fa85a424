// From angles to servo targets: clamping, and the deadband policies.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "vergence/control/move_planner.hpp"
#include "vergence/geometry/joint_mapping.hpp"

namespace vergence::control {
namespace {

ControlCommand commandFor(const ServosConfig& servos, rig::JointPositions p, MovePolicy policy) {
  ControlCommand command;
  command.angles = anglesOf(servos, p);
  command.policy = {policy, policy, policy, policy};
  return command;
}

TEST(MovePlanner, LargeMovesGoStraightThere) {
  const ServosConfig servos = defaultServos();
  const rig::JointPositions now{5984, 5984, 5984, 5984};
  const auto plan = planMove(servos, now, commandFor(servos, {6100, 5900, 6400, 5500},
                                                     MovePolicy::Decisive));
  EXPECT_EQ(plan.now, (rig::JointPositions{6100, 5900, 6400, 5500}));
  EXPECT_FALSE(plan.then);
  EXPECT_FALSE(plan.below_deadband[2]);
}

TEST(MovePlanner, DecisiveSmallMoveOvershootsAndReturnsBothAboveTheDeadband) {
  const ServosConfig servos = defaultServos();
  const rig::JointPositions now{5984, 5984, 6000, 5984};
  const auto plan = planMove(servos, now, commandFor(servos, {5984, 5984, 6007, 5984},
                                                     MovePolicy::Decisive));
  ASSERT_TRUE(plan.then);
  const double deadband = servos.joint(Joint::Left).deadband_qus;
  EXPECT_GT(std::abs(plan.now[2] - now[2]), deadband);
  EXPECT_GT(std::abs((*plan.then)[2] - plan.now[2]), deadband);
  EXPECT_EQ((*plan.then)[2], 6007);
  EXPECT_FALSE(plan.below_deadband[2]);
  EXPECT_FALSE(plan.moved[0]);
}

TEST(MovePlanner, OvershootTurnsAroundAtALimit) {
  const ServosConfig servos = defaultServos();
  const int max = servos.joint(Joint::Left).max_qus;
  const rig::JointPositions now{5984, 5984, max - 8, 5984};
  const auto plan =
      planMove(servos, now, commandFor(servos, {5984, 5984, max - 2, 5984}, MovePolicy::Decisive));
  ASSERT_TRUE(plan.then);
  EXPECT_LT(plan.now[2], now[2]);
  EXPECT_LE(plan.now[2], max);
  EXPECT_EQ((*plan.then)[2], max - 2);
}

TEST(MovePlanner, HoldIfSmallKeepsTheJointAndSaysSo) {
  const ServosConfig servos = defaultServos();
  const rig::JointPositions now{5984, 5984, 5984, 5984};
  const auto plan =
      planMove(servos, now, commandFor(servos, {5990, 5984, 5984, 5984}, MovePolicy::HoldIfSmall));
  EXPECT_TRUE(plan.empty());
  EXPECT_TRUE(plan.below_deadband[0]);
}

TEST(MovePlanner, SendAsIsSendsSmallStepsAndFlagsThem) {
  const ServosConfig servos = defaultServos();
  const rig::JointPositions now{5984, 5984, 5984, 5984};
  const auto plan =
      planMove(servos, now, commandFor(servos, {5984, 5984, 5987, 5984}, MovePolicy::SendAsIs));
  EXPECT_EQ(plan.now[2], 5987);
  EXPECT_TRUE(plan.below_deadband[2]);
}

TEST(MovePlanner, NeverOutsideTheLimits) {
  const ServosConfig servos = defaultServos();
  const rig::JointPositions now{5984, 5984, 5984, 5984};
  ControlCommand command;
  command.angles = {80, -70, 60, -100};
  const auto plan = planMove(servos, now, command);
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
  command.angles = anglesOf(servos, {6200, 5984, 6100, 5984});
  command.angles.left_deg = std::nan("");
  const auto plan = planMove(servos, now, command);
  EXPECT_EQ(plan.now[2], 6100);
  EXPECT_EQ(plan.now[0], 6200);
}

TEST(MovePlanner, AnglesRoundTripThroughPositions) {
  const ServosConfig servos = defaultServos();
  const rig::JointPositions p{6100, 5800, 6500, 5400};
  ControlCommand command;
  command.angles = anglesOf(servos, p);
  EXPECT_EQ(planMove(servos, neutralPositions(servos), command).now, p);
}

}  // namespace
}  // namespace vergence::control

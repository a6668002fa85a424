// Geometric vergence: one command puts the face on both optical axes, pan balances the
// vergence, triggers behave, the neck's limits are respected.
#include <gtest/gtest.h>

#include <cmath>

#include "control_test_support.hpp"
#include "vergence/control/aim.hpp"
#include "vergence/control/controller.hpp"
#include "vergence/control/geometric_controller.hpp"
#include "vergence/control/joint_angles.hpp"
#include "vergence/control/move_planner.hpp"
#include "vergence/geometry/joint_mapping.hpp"

namespace vergence::control {
namespace {

using testing::defaultContext;
using testing::observe;
using testing::projectInto;

void expectCentred(const ControlContext& c, const geometry::HeadAngles& a, const cv::Vec3d& p) {
  for (geometry::Eye eye : {geometry::Eye::Left, geometry::Eye::Right}) {
    const auto pixel = projectInto(c, a, eye, p);
    ASSERT_TRUE(pixel);
    EXPECT_NEAR(pixel->x, c.camera(eye).cx(), 0.01);
    EXPECT_NEAR(pixel->y, c.camera(eye).cy(), 0.01);
  }
}

TEST(GeometricController, OneFixationCentresTheFaceInBothEyes) {
  const ControlContext c = defaultContext();
  GeometricController controller(c);
  const geometry::HeadAngles start{4, -2, 1.5, 0.5};
  for (const cv::Vec3d& p : {cv::Vec3d(30, -20, 500), cv::Vec3d(-120, 40, 900), cv::Vec3d(0, 0, 160)}) {
    const auto command = controller.update(observe(c, start, p), {start, 0, std::nullopt});
    ASSERT_TRUE(command);
    EXPECT_TRUE(command->fixation);
    expectCentred(c, command->angles, p);
  }
}

TEST(GeometricController, PanMakesTheVergenceSymmetric) {
  const ControlContext c = defaultContext();
  GeometricController controller(c);
  const cv::Vec3d p(200, 0, 600);
  const auto command = controller.update(observe(c, {}, p), {{}, 0, std::nullopt});
  ASSERT_TRUE(command);
  EXPECT_GT(command->angles.pan_deg, 15);
  EXPECT_NEAR(command->angles.left_deg, command->angles.right_deg, 1e-9);
}

TEST(GeometricController, AtThePanLimitTheEyesStillFixate) {
  const ControlContext c = defaultContext();
  GeometricController controller(c);
  // 60 degrees to the right: beyond the pan's 45.
  const cv::Vec3d p(600 * std::tan(60 * M_PI / 180), 0, 600);
  geometry::HeadAngles start{40, 0, 10, -10};
  const auto command = controller.update(observe(c, start, p, 40), {start, 0, std::nullopt});
  ASSERT_TRUE(command);
  const geometry::AngleRange pan = geometry::angleRange(c.servos.joint(Joint::Pan));
  EXPECT_NEAR(command->angles.pan_deg, pan.high_deg, 1e-9);
  expectCentred(c, command->angles, p);
}

TEST(GeometricController, HoldsWhenBothEyesAreWithinTolerance) {
  const ControlContext c = defaultContext();
  GeometricController controller(c);
  const cv::Vec3d p(0, 0, 700);
  const auto a = c.head.lookAt(p);
  ASSERT_TRUE(a);
  EXPECT_FALSE(controller.update(observe(c, *a, p), {*a, 0, std::nullopt}));
}

TEST(GeometricController, AVerticalDisparityNoJointCanRemoveStillCountsAsOnTarget) {
  // The eyes see the face 4 px apart vertically (their mounts, their principal points): the
  // tilt centres the pair's mean, no joint does more, and that must be on target, or the head
  // never converges (seed-like heads did so until every calibration sample's 20 s ran out).
  const ControlContext c = defaultContext();
  const cv::Vec3d p(0, 0, 700);
  const auto a = c.head.lookAt(p);
  ASSERT_TRUE(a);
  vision::StereoFaces faces = observe(c, *a, p);
  ASSERT_TRUE(faces.both());
  faces.eyes[0]->centre.y -= 2.0;
  faces.eyes[1]->centre.y += 2.0;
  faces.eyes[1]->centre.x += 0.8;
  EXPECT_NEAR(worstOffsetPx(faces, c.cameras), std::hypot(0.8, 0.0), 1e-9);
  EXPECT_TRUE(facesOnTarget(faces, c.cameras, c.control.converge_tolerance_px));
  GeometricController controller(c);
  EXPECT_FALSE(controller.update(faces, {*a, 0, std::nullopt}));
  // The mean off by as much is off target: the tilt can fix that.
  faces.eyes[0]->centre.y += 4.0;
  EXPECT_NEAR(worstOffsetPx(faces, c.cameras), std::hypot(0.8, 2.0), 1e-9);
  EXPECT_FALSE(facesOnTarget(faces, c.cameras, c.control.converge_tolerance_px));
}

TEST(GeometricController, OnCommandFixatesOncePerRequest) {
  ControlContext c = defaultContext();
  c.control.geometric_trigger = GeometricTrigger::OnCommand;
  GeometricController controller(c);
  const cv::Vec3d p(50, 0, 400);
  const auto faces = observe(c, {}, p);
  EXPECT_FALSE(controller.update(faces, {{}, 0, std::nullopt}));
  EXPECT_TRUE(controller.requestFixation());
  EXPECT_TRUE(controller.update(faces, {{}, 0, std::nullopt}));
  EXPECT_FALSE(controller.update(faces, {{}, 0, std::nullopt}));
}

TEST(GeometricController, EyesOffTargetMoveDecisivelyNeckChangesBelowDeadbandAreHeld) {
  const ControlContext c = defaultContext();
  GeometricController controller(c);
  const cv::Vec3d p(0, 0, 700);
  auto a = *c.head.lookAt(p);
  a.left_deg += 0.3;  // about 2.2 px off in the left eye: beyond the 2 px tolerance
  const auto command = controller.update(observe(c, a, p), {a, 0, std::nullopt});
  ASSERT_TRUE(command);
  EXPECT_EQ(command->policy[static_cast<int>(Joint::Left)], MovePolicy::Decisive);
  EXPECT_EQ(command->policy[static_cast<int>(Joint::Right)], MovePolicy::HoldIfSmall);
  EXPECT_EQ(command->policy[static_cast<int>(Joint::Pan)], MovePolicy::HoldIfSmall);
  // The neck change is tiny: it is kept, and the eyes alone fixate.
  EXPECT_DOUBLE_EQ(command->angles.pan_deg, a.pan_deg);
  expectCentred(c, command->angles, p);
}

// A fixation that turns the neck gets it there: the eyes are aimed for the new pan. A reversal
// of just the pan's deadband is what the planner swallows under HoldIfSmall; sent decisively it
// overshoots and returns. On a frame taken while moving the neck is on its way: no overshoot.
TEST(GeometricController, ANeckTurnTheEyesWereAimedForIsNotSwallowed) {
  const ControlContext c = defaultContext();
  const JointConfig& pan = c.servos.joint(Joint::Pan);
  // Pan on a whole pulse; the face where a fixation turns it back by just its deadband (the
  // neck came from below): not below the deadband, so aimAt turns it, and a reversal no
  // larger, which a horn resting on its lower side does not follow.
  const int from_qus = pan.neutral_qus + 80;
  const int to_qus = from_qus - static_cast<int>(std::lround(pan.deadband_qus));
  ASSERT_EQ(from_qus - to_qus, pan.deadband_qus);  // a whole deadband, as configured
  const geometry::HeadAngles start{c.angleOf(Joint::Pan, from_qus), 0, 3, 3};
  const cv::Vec3d p = pointAhead(c, c.angleOf(Joint::Pan, to_qus), start.tilt_deg, 600);
  GeometricController controller(c);
  const auto command = controller.update(observe(c, start, p), {start, 0, std::nullopt});
  ASSERT_TRUE(command);
  ASSERT_NE(command->angles.pan_deg, start.pan_deg);
  EXPECT_EQ(command->policy[static_cast<int>(Joint::Pan)], MovePolicy::Decisive);
  rig::JointPositions current{};
  for (Joint joint : kAllJoints) {
    current[static_cast<int>(joint)] = c.clampedPositionOf(joint, jointAngle(start, joint));
  }
  const Approach from_below{1, 1, 1, 1};
  const MovePlan plan = planMove(c, current, *command, from_below);
  const int i = static_cast<int>(Joint::Pan);
  EXPECT_TRUE(plan.moved[i]);
  ASSERT_TRUE(plan.then);
  EXPECT_EQ((*plan.then)[i], c.clampedPositionOf(Joint::Pan, command->angles.pan_deg));
  // Under HoldIfSmall the same plan leaves the neck where it was and the eyes aimed for a pan
  // never sent: the old fixation's trap.
  ControlCommand held = *command;
  held.policy[i] = MovePolicy::HoldIfSmall;
  EXPECT_FALSE(planMove(c, current, held, from_below).moved[i]);
  // Mid-move, the same view is not a reason to overshoot.
  HeadState moving{start, 0, std::nullopt};
  moving.moving = true;
  const auto on_the_way = controller.update(observe(c, start, p), moving);
  ASSERT_TRUE(on_the_way);
  EXPECT_EQ(on_the_way->policy[i], MovePolicy::HoldIfSmall);
}

}  // namespace
}  // namespace vergence::control

// Gradual vergence: the seed's equation 3.2 in angles, pan taking the asymmetry.
#include <gtest/gtest.h>

#include "control_test_support.hpp"
#include "vergence/control/gradual_controller.hpp"

namespace vergence::control {
namespace {

vision::StereoFaces facesAt(cv::Point2d left, cv::Point2d right) {
  vision::StereoFaces faces;
  faces.eyes[0] = vision::FaceMeasurement{{left.x - 30, left.y - 30, 60, 60}, left, true, 0, 20};
  faces.eyes[1] = vision::FaceMeasurement{{right.x - 30, right.y - 30, 60, 60}, right, true, 0, 20};
  return faces;
}

TEST(GradualController, StepsByTheGainTimesThePixelOffset) {
  const ControlContext c = testing::defaultContext();
  GradualController controller(c);
  // 10 px right of centre in both eyes, 6 px above.
  const auto command = controller.update(facesAt({330, 234}, {330, 234}), {{}, 0, std::nullopt});
  ASSERT_TRUE(command);
  const double step = 10 * c.control.gradual_gain_qus_per_px / 44.8;
  EXPECT_NEAR(command->angles.left_deg, step, 1e-9);   // inward
  EXPECT_NEAR(command->angles.right_deg, -step, 1e-9); // outward
  EXPECT_NEAR(command->angles.tilt_deg, 6 / 44.8, 1e-9);  // up
  EXPECT_EQ(command->policy[0], MovePolicy::SendAsIs);
}

TEST(GradualController, PanTakesTheAsymmetryAndTheEyesGiveItBack) {
  const ControlContext c = testing::defaultContext();
  GradualController controller(c);
  const geometry::HeadAngles head{0, 0, 12, 2};
  const auto command = controller.update(facesAt({320, 240}, {320, 240}), {head, 0, std::nullopt});
  ASSERT_TRUE(command);
  const double pan = GradualController::kPanShare * 5;
  EXPECT_NEAR(command->angles.pan_deg, pan, 1e-9);
  EXPECT_NEAR(command->angles.left_deg, 12 - pan, 1e-9);
  EXPECT_NEAR(command->angles.right_deg, 2 + pan, 1e-9);
}

TEST(GradualController, HoldsOnTargetWithSymmetricVergence) {
  const ControlContext c = testing::defaultContext();
  GradualController controller(c);
  EXPECT_FALSE(controller.update(facesAt({321, 240}, {319.5, 241}), {{0, 0, 4, 4}, 0, std::nullopt}));
}

}  // namespace
}  // namespace vergence::control

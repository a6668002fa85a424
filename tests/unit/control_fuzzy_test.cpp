// Fuzzy vergence on synthetic stereo pairs: the eyes turn towards the match of their central
// windows, either way, by the fuzzy system's step and never past the match; the neck follows
// a face when one is seen.
#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "control_test_support.hpp"
#include "vergence/control/fuzzy_controller.hpp"
#include "vergence/control/fuzzy_vergence_rules.hpp"
#include "vergence/control/move_planner.hpp"

namespace vergence::control {
namespace {

cv::Mat texture(unsigned seed) {
  cv::Mat noise(480, 640, CV_8UC1);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
  cv::Mat smooth;
  cv::GaussianBlur(noise, smooth, cv::Size(0, 0), 2.0);
  cv::normalize(smooth, smooth, 0, 255, cv::NORM_MINMAX);
  return smooth;
}

// A fronto-parallel textured plane seen with a disparity: the right eye sees the left's
// content `disparity_px` to the right (negative: the plane is nearer than the gaze).
EyeImages pairWithDisparity(double disparity_px, unsigned seed = 1) {
  const cv::Mat left = texture(seed);
  cv::Mat right;
  const cv::Mat m = (cv::Mat_<double>(2, 3) << 1, 0, disparity_px, 0, 1, 0);
  cv::warpAffine(left, right, m, left.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
  return {{left, right}};
}

// Eyes verged symmetrically on a point 954 mm ahead (3 degrees each).
const geometry::HeadAngles kVerged{0, 0, 3, 3};

double totalVergence(const geometry::HeadAngles& a) { return a.left_deg + a.right_deg; }

double matchDeg(const ControlContext& c, double disparity_px) {
  return std::atan(std::abs(disparity_px) / c.camera(geometry::Eye::Left).fx()) * 180 / M_PI;
}

TEST(FuzzyController, ANearerPlaneMakesTheEyesVerge) {
  const ControlContext c = testing::defaultContext();
  FuzzyController controller(c);
  const EyeImages images = pairWithDisparity(-12);
  const FuzzyVergence v = controller.vergence(images, {}, {kVerged, 0, std::nullopt});
  ASSERT_TRUE(v.correlation);
  EXPECT_EQ(v.direction, "match");
  EXPECT_NEAR(v.correlation->peak_shift_px, -12, 0.2);
  EXPECT_NEAR(v.gaze_depth_mm, 50 / std::tan(3 * M_PI / 180), 1e-6);
  EXPECT_GT(v.step_deg, 0);
  EXPECT_LE(v.step_deg, matchDeg(c, 12.2));  // never past the match (found within 0.2 px)
  const auto command = controller.updateWithImages({}, {kVerged, 0, std::nullopt}, images);
  ASSERT_TRUE(command);
  // Both eyes turn inward by half of it; the neck stays (no face to follow).
  EXPECT_NEAR(command->angles.left_deg, 3 + v.step_deg / 2, 1e-9);
  EXPECT_NEAR(command->angles.right_deg, 3 + v.step_deg / 2, 1e-9);
  EXPECT_DOUBLE_EQ(command->angles.pan_deg, 0);
  EXPECT_DOUBLE_EQ(command->angles.tilt_deg, 0);
}

TEST(FuzzyController, AFartherPlaneMakesTheEyesDiverge) {
  const ControlContext c = testing::defaultContext();
  FuzzyController controller(c);
  const EyeImages images = pairWithDisparity(9);
  const auto command = controller.updateWithImages({}, {kVerged, 0, std::nullopt}, images);
  ASSERT_TRUE(command);
  const double step = totalVergence(command->angles) - totalVergence(kVerged);
  EXPECT_LT(step, 0);
  EXPECT_GE(step, -matchDeg(c, 9.2));  // the profile finds the shift within 0.2 px
  EXPECT_NEAR(command->angles.left_deg, command->angles.right_deg, 1e-9);
}

TEST(FuzzyController, TheStepIsTheFuzzySystemsWhenThatIsShortOfTheMatch) {
  // A large disparity: the rules' step (for the ZNCC at zero shift and the gaze depth) is
  // smaller than the way to the match, and is what the eyes get.
  const ControlContext c = testing::defaultContext();
  FuzzyController controller(c);
  const FuzzyVergence v = controller.vergence(pairWithDisparity(-150), {}, {kVerged, 0, std::nullopt});
  ASSERT_TRUE(v.correlation);
  EXPECT_EQ(v.direction, "match");
  EXPECT_NEAR(v.fuzzy_deg, fuzzy::vergenceStepSizeDeg(v.correlation->zncc, v.gaze_depth_mm),
              1e-12);
  ASSERT_LT(v.fuzzy_deg, matchDeg(c, 150));
  EXPECT_NEAR(v.step_deg, v.fuzzy_deg, 1e-12);
}

TEST(FuzzyController, RepeatedStepsCloseTheDisparityFromEitherSide) {
  // The eyes' images shift by fx * (change of total vergence) between the eyes: simulate that
  // and check that the disparity closes to within the hold band in a few steps.
  const ControlContext c = testing::defaultContext();
  const double fx = c.camera(geometry::Eye::Left).fx();
  for (double start : {-80.0, -20.0, 15.0, 60.0}) {
    FuzzyController controller(c);
    geometry::HeadAngles head = kVerged;
    double disparity = start;
    int steps = 0;
    for (; steps < 30; ++steps) {
      const auto command =
          controller.updateWithImages({}, {head, 0, std::nullopt}, pairWithDisparity(disparity));
      if (!command) break;
      const double change = totalVergence(command->angles) - totalVergence(head);
      disparity += fx * std::tan(change * M_PI / 180);
      head = command->angles;
    }
    EXPECT_LE(std::abs(disparity), FuzzyController::kHoldShiftPx + 0.2) << start;
    EXPECT_LT(steps, 30) << start;
  }
}

TEST(FuzzyController, MatchedEyesHoldStill) {
  const ControlContext c = testing::defaultContext();
  FuzzyController controller(c);
  EXPECT_FALSE(controller.updateWithImages({}, {kVerged, 0, std::nullopt}, pairWithDisparity(0)));
  EXPECT_FALSE(controller.updateWithImages({}, {kVerged, 0, std::nullopt}, pairWithDisparity(0.3)));
}

TEST(FuzzyController, AFlatSceneGivesNoReasonToMove) {
  const ControlContext c = testing::defaultContext();
  FuzzyController controller(c);
  const cv::Mat flat(480, 640, CV_8UC1, cv::Scalar(100));
  EXPECT_FALSE(controller.updateWithImages({}, {kVerged, 0, std::nullopt}, {{flat, flat}}));
}

TEST(FuzzyController, WithoutAClearMatchTheRuleBaseDecidesAsPublished) {
  // Unrelated images: no peak worth the name, so the step is the rules' own, whose sign comes
  // from the gaze depth: verge when the gaze is far, diverge when it is near.
  const ControlContext c = testing::defaultContext();
  FuzzyController controller(c);
  cv::Mat left = texture(3), right = texture(4);
  const EyeImages images{{left, right}};
  const FuzzyVergence far = controller.vergence(images, {}, {{0, 0, 0.5, 0.5}, 0, std::nullopt});
  const FuzzyVergence near = controller.vergence(images, {}, {{0, 0, 14, 14}, 0, std::nullopt});
  ASSERT_TRUE(far.correlation && near.correlation);
  ASSERT_LT(far.correlation->peak, FuzzyController::kMinPeak);
  EXPECT_EQ(far.direction, "rules");
  EXPECT_GT(far.step_deg, 3);
  EXPECT_LT(near.step_deg, -3);
}

TEST(FuzzyController, TheNeckFollowsAFaceAndTheEyesKeepTheirVergence) {
  // A face 10 degrees to the right at the gaze depth; the central windows already match.
  const ControlContext c = testing::defaultContext();
  FuzzyController controller(c);
  const double depth = 50 / std::tan(3 * M_PI / 180);
  const cv::Vec3d face(depth * std::tan(10 * M_PI / 180), 0, depth);
  const vision::StereoFaces faces = testing::observe(c, kVerged, face);
  ASSERT_TRUE(faces.both());
  const auto command =
      controller.updateWithImages(faces, {kVerged, 0, std::nullopt}, pairWithDisparity(0));
  ASSERT_TRUE(command);
  EXPECT_NEAR(command->angles.pan_deg, 10, 1.0);
  EXPECT_NEAR(totalVergence(command->angles), totalVergence(kVerged), 1e-9);
  EXPECT_NEAR(command->angles.left_deg, command->angles.right_deg, 1e-9);
  EXPECT_NEAR(command->angles.tilt_deg, 0, 0.1);
}

TEST(FuzzyController, ASmallVersionErrorIsTheEyesNotTheNeck) {
  // A pixel to the right in both eyes: less than the pan's deadband, so both eyes turn right.
  const ControlContext c = testing::defaultContext();
  FuzzyController controller(c);
  vision::StereoFaces faces;
  for (int eye = 0; eye < 2; ++eye)
    faces.eyes[eye] = vision::FaceMeasurement{{291.5, 210, 60, 60}, {321.5, 240}, true, 0, 20};
  const auto command =
      controller.updateWithImages(faces, {kVerged, 0, std::nullopt}, pairWithDisparity(0));
  ASSERT_TRUE(command);
  EXPECT_DOUBLE_EQ(command->angles.pan_deg, 0);
  EXPECT_GT(command->angles.left_deg, 3);   // the left eye inward: to the right
  EXPECT_LT(command->angles.right_deg, 3);  // the right eye outward: to the right
  EXPECT_NEAR(totalVergence(command->angles), 6, 1e-9);
}

TEST(FuzzyController, ItsTargetsStayInsideTheJointLimits) {
  // Eyes near their inner limit and a plane nearer still: the rules ask for more than the
  // joints have, and the planner clamps it (and says so).
  const ControlContext c = testing::defaultContext();
  FuzzyController controller(c);
  const double max_deg = (c.servos.joint(Joint::Left).max_qus - c.servos.joint(Joint::Left).neutral_qus) /
                         c.servos.joint(Joint::Left).qus_per_degree;
  const geometry::HeadAngles head{0, 0, max_deg - 0.5, max_deg - 0.5};
  const auto command =
      controller.updateWithImages({}, {head, 0, std::nullopt}, pairWithDisparity(-100));
  ASSERT_TRUE(command);
  ASSERT_GT(command->angles.left_deg, max_deg);
  rig::JointPositions current{};
  for (Joint j : kAllJoints)
    current[static_cast<int>(j)] = c.clampedPositionOf(j, j == Joint::Left || j == Joint::Right ? max_deg - 0.5 : 0);
  const MovePlan plan = planMove(c, current, *command);
  for (Joint j : kAllJoints) {
    const JointConfig& joint = c.servos.joint(j);
    EXPECT_GE(plan.now[static_cast<int>(j)], joint.min_qus);
    EXPECT_LE(plan.now[static_cast<int>(j)], joint.max_qus);
  }
  EXPECT_TRUE(plan.at_limit[static_cast<int>(Joint::Left)]);
  EXPECT_TRUE(plan.at_limit[static_cast<int>(Joint::Right)]);
}

}  // namespace
}  // namespace vergence::control

// The depth's error bar carries the calibration's uncertainty: vergence error ~ depth^2 / baseline.
#include <cmath>

#include <gtest/gtest.h>

#include "control_test_support.hpp"
#include "vergence/control/aim.hpp"
#include "vergence/control/depth_estimator.hpp"

namespace vergence::control {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

struct Fixation {
  geometry::HeadAngles angles;
  vision::StereoFaces faces;
};

Fixation fixate(const ControlContext& context, double depth_mm) {
  const cv::Vec3d point{0, 0, depth_mm};
  const auto angles = aimAt(context, point, geometry::HeadAngles{});
  EXPECT_TRUE(angles.has_value());
  return {*angles, testing::observe(context, *angles, point)};
}

TEST(DepthCalibrationSigma, WithoutCovarianceTheCalibrationAddsNothing) {
  const ControlContext context = testing::defaultContext();
  const Fixation f = fixate(context, 500);
  const auto reading = estimateDepth(context, f.angles, f.faces);
  ASSERT_TRUE(reading.has_value());
  EXPECT_EQ(reading->calibration_sigma_mm, 0.0);
}

TEST(DepthCalibrationSigma, IndependentOffsetsGrowWithTheSquareOfTheDepth) {
  const ControlContext context = testing::defaultContext(100);
  const double offset_sigma_deg = 0.02;
  VergenceCovariance covariance{};
  covariance[0] = covariance[10] = offset_sigma_deg * offset_sigma_deg;  // offsets only
  for (double depth : {300.0, 1000.0}) {
    const Fixation f = fixate(context, depth);
    const auto plain = estimateDepth(context, f.angles, f.faces);
    const auto with = estimateDepth(context, f.angles, f.faces, covariance);
    ASSERT_TRUE(plain && with);
    // Two independent eyes: sqrt(2) sigma on the vergence, depth^2 / b per radian.
    const double expected = depth * depth / 100.0 * std::sqrt(2.0) * offset_sigma_deg * kDegToRad;
    EXPECT_NEAR(with->calibration_sigma_mm, expected, 0.03 * expected) << depth;
    EXPECT_NEAR(with->sigma_mm, std::hypot(plain->sigma_mm, with->calibration_sigma_mm), 1e-9);
    EXPECT_NEAR(with->depth_mm, plain->depth_mm, 1e-9);  // the reading itself is unchanged
  }
}

TEST(DepthCalibrationSigma, OffsetsThatMoveTogetherLeaveTheVergenceAlone) {
  // Fully anti-correlated in the angle convention where both eyes turning the same way keeps
  // the vergence: the depth hardly moves, whatever the single-eye sigma.
  const ControlContext context = testing::defaultContext(100);
  const Fixation f = fixate(context, 600);
  const double s2 = 0.05 * 0.05;
  VergenceCovariance same{}, opposite{};
  same[0] = same[10] = opposite[0] = opposite[10] = s2;
  same[2] = same[8] = s2;
  opposite[2] = opposite[8] = -s2;
  const auto a = estimateDepth(context, f.angles, f.faces, same);
  const auto b = estimateDepth(context, f.angles, f.faces, opposite);
  ASSERT_TRUE(a && b);
  // One of the two correlations is the common turn (no depth change), the other doubles it.
  EXPECT_LT(std::min(a->calibration_sigma_mm, b->calibration_sigma_mm),
            0.05 * std::max(a->calibration_sigma_mm, b->calibration_sigma_mm));
}

// A frame taken while the horns moved: the angles are known to their pose sigma only. One eye's
// sigma moves the vergence by itself (depth^2 / b per radian), and nothing is added at rest.
TEST(DepthPoseSigma, AVergenceEyesSigmaGrowsWithTheSquareOfTheDepth) {
  const ControlContext context = testing::defaultContext(100);
  const double sigma_deg = 0.05;
  for (double depth : {300.0, 1000.0}) {
    const Fixation f = fixate(context, depth);
    EXPECT_EQ(poseDepthSigmaMm(context, f.angles, f.faces, {0, 0, 0, 0}).value_or(-1), 0.0);
    const auto left = poseDepthSigmaMm(context, f.angles, f.faces, {0, 0, sigma_deg, 0});
    const auto both = poseDepthSigmaMm(context, f.angles, f.faces, {0, 0, sigma_deg, sigma_deg});
    ASSERT_TRUE(left && both);
    const double expected = depth * depth / 100.0 * sigma_deg * kDegToRad;
    EXPECT_NEAR(*left, expected, 0.05 * expected) << depth;
    EXPECT_NEAR(*both, std::sqrt(2.0) * *left, 0.05 * *left) << depth;  // independent eyes
  }
}

}  // namespace
}  // namespace vergence::control

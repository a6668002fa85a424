// The face point's Kalman filter: velocity from noisy points, extrapolation, outliers, a
// measurement's own uncertainty weighing it.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "vergence/control/target_filter.hpp"

namespace vergence::control {
namespace {

TEST(TargetFilter, LearnsAConstantVelocityFromNoisyPoints) {
  TargetFilter filter(400);  // a steady walker: little acceleration expected
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 1.0);
  const cv::Vec3d start(-100, 20, 600), velocity(150, -40, 30);
  const cv::Matx33d r = TargetFilter::pointCovariance(start, 1.0, 1.0);
  for (int i = 0; i < 60; ++i) {
    const double t = i / 30.0;
    const cv::Vec3d truth = start + velocity * t;
    filter.update(t, truth + cv::Vec3d(noise(rng), noise(rng), noise(rng)), r);
  }
  const double t_end = 59 / 30.0;
  EXPECT_LT(cv::norm(filter.velocity() - velocity), 25.0);
  // 200 ms ahead: where the face will be when the servos get there.
  const cv::Vec3d ahead = filter.positionAt(t_end + 0.2);
  EXPECT_LT(cv::norm(ahead - (start + velocity * (t_end + 0.2))), 6.0);
  EXPECT_GT(filter.speedSignificance(), 5.0);
}

TEST(TargetFilter, AStillFaceHasNoSignificantSpeed) {
  TargetFilter filter;
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0, 1.0);
  const cv::Vec3d p(0, 0, 600);
  const cv::Matx33d r = TargetFilter::pointCovariance(p, 1.0, 1.0);
  for (int i = 0; i < 90; ++i) filter.update(i / 30.0, p + cv::Vec3d(noise(rng), noise(rng), noise(rng)), r);
  EXPECT_LT(filter.speedSignificance(), 3.0);
  EXPECT_LT(cv::norm(filter.position() - p), 1.0);
}

TEST(TargetFilter, AnOutlierIsRejectedAndAPersistentJumpRestartsTheTrack) {
  TargetFilter filter;
  const cv::Vec3d p(0, 0, 600);
  const cv::Matx33d r = TargetFilter::pointCovariance(p, 1.0, 1.0);
  for (int i = 0; i < 30; ++i) filter.update(i / 30.0, p, r);
  EXPECT_FALSE(filter.update(1.0, p + cv::Vec3d(300, 0, 0), r));
  EXPECT_LT(cv::norm(filter.position() - p), 1.0);
  EXPECT_TRUE(filter.update(1.04, p, r));
  const cv::Vec3d moved = p + cv::Vec3d(0, 0, 400);
  for (int i = 0; i < TargetFilter::kRejectsBeforeRestart - 1; ++i) {
    EXPECT_FALSE(filter.update(1.1 + i * 0.033, moved, r));
  }
  EXPECT_TRUE(filter.update(1.3, moved, r));
  EXPECT_LT(cv::norm(filter.position() - moved), 1e-6);
}

TEST(TargetFilter, AnUncertainMeasurementMovesTheEstimateLess) {
  const cv::Vec3d p(0, 0, 600);
  const cv::Vec3d seen = p + cv::Vec3d(6, 0, 0);
  double moved[2];
  for (int k = 0; k < 2; ++k) {
    TargetFilter filter;
    const cv::Matx33d sure = TargetFilter::pointCovariance(p, 2.0, 2.0);
    for (int i = 0; i < 30; ++i) filter.update(i / 30.0, p, sure);
    const double sigma = k == 0 ? 2.0 : 20.0;  // at rest, or a frame taken mid-move
    filter.update(1.0, seen, TargetFilter::pointCovariance(seen, sigma, sigma));
    moved[k] = filter.position()[0];
  }
  EXPECT_GT(moved[0], 3 * moved[1]);
  EXPECT_GT(moved[1], 0.0);
}

// A still face sets off at 300 mm/s and the next measurement comes 0.2 s later (frames measured
// only at rest, on a camera whose latency is learnt). One position after a gap does not tell the
// velocity: the estimate stays near the mean speed over the gap and uncertain. With one constant
// acceleration per interval it was twice the mean speed with no uncertainty left, the next,
// truthful, frame was rejected as an outlier and the aim ran 100 mm ahead of the face.
TEST(TargetFilter, OnePositionAfterAGapLeavesTheVelocityUncertain) {
  TargetFilter filter;
  const cv::Vec3d p(0, 0, 600);
  const cv::Matx33d r = TargetFilter::pointCovariance(p, 1.0, 1.0);
  for (int i = 0; i <= 30; ++i) filter.update(i / 30.0, p, r);
  const double gap = 0.2, speed = 300;
  ASSERT_TRUE(filter.update(1.0 + gap, p + cv::Vec3d(speed * gap, 0, 0), r));
  EXPECT_GT(filter.velocity()[0], 0.0);
  EXPECT_LT(filter.velocity()[0], 1.6 * speed);
  EXPECT_GT(std::sqrt(filter.velocityCovariance()(0, 0)),
            0.25 * TargetFilter::kDefaultAccelSigma * gap);
  // The face went on at the same speed: the track takes it and its speed comes closer.
  EXPECT_TRUE(filter.update(1.0 + 2 * gap, p + cv::Vec3d(2 * speed * gap, 0, 0), r));
  EXPECT_LT(std::abs(filter.velocity()[0] - speed), 0.3 * speed);
}

TEST(TargetFilter, PointCovarianceIsLongAlongTheLineOfSight) {
  const cv::Matx33d c = TargetFilter::pointCovariance({0, 0, 1000}, 1.0, 10.0);
  EXPECT_NEAR(c(2, 2), 100.0, 1e-9);
  EXPECT_NEAR(c(0, 0), 1.0, 1e-9);
  EXPECT_NEAR(c(0, 2), 0.0, 1e-9);
}

}  // namespace
}  // namespace vergence::control

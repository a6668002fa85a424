// Target motion: each path's shape and speed, the random walk's bounds, smoothness and
// determinism, and placing the target.
#include <gtest/gtest.h>

#include <cmath>

#include "vergence/sim/target_motion.hpp"

namespace vergence::sim {
namespace {

SimTargetConfig path(SimMotion motion, double speed = 100) {
  SimTargetConfig c;
  c.motion = motion;
  c.position_mm = {20, -10, 700};
  c.speed_mm_s = speed;
  c.width_mm = 300;
  c.height_mm = 150;
  return c;
}

// Mean speed over `seconds`, sampled finely.
double meanSpeed(const TargetMotion& m, double seconds) {
  double length = 0;
  constexpr double dt = 0.001;
  for (double t = 0; t < seconds; t += dt) length += cv::norm(m.position(t + dt) - m.position(t));
  return length / seconds;
}

TEST(SimTargetMotion, FixedStaysPut) {
  const TargetMotion m(path(SimMotion::Fixed), 1);
  EXPECT_EQ(m.position(0), cv::Vec3d(20, -10, 700));
  EXPECT_EQ(m.position(100), cv::Vec3d(20, -10, 700));
}

TEST(SimTargetMotion, LineGoesBackAndForthAlongXAtTheSpeed) {
  const TargetMotion m(path(SimMotion::Line), 1);
  EXPECT_NEAR(cv::norm(m.position(0) - cv::Vec3d(20, -10, 700)), 0, 1e-9);
  EXPECT_NEAR(m.position(1.5)[0], 20 + 150, 1e-9);  // the end, 150 mm away, after 1.5 s
  EXPECT_NEAR(m.position(4.5)[0], 20 - 150, 1e-9);
  EXPECT_NEAR(m.position(4.5)[2], 700, 1e-9);
  EXPECT_NEAR(meanSpeed(m, 6), 100, 0.5);
}

TEST(SimTargetMotion, CircleKeepsItsRadiusAndSpeed) {
  const TargetMotion m(path(SimMotion::Circle, 150), 1);
  for (double t = 0; t < 5; t += 0.37) {
    const cv::Vec3d d = m.position(t) - cv::Vec3d(20, -10, 700);
    EXPECT_NEAR(std::hypot(d[0], d[1]), 150, 1e-9);
    EXPECT_NEAR(d[2], 0, 1e-9);
  }
  EXPECT_NEAR(meanSpeed(m, 5), 150, 0.5);
}

TEST(SimTargetMotion, FigureEightSpansItsBoxAtTheMeanSpeed) {
  const TargetMotion m(path(SimMotion::FigureEight), 1);
  double x_max = -1e9, y_max = -1e9;
  for (double t = 0; t < 20; t += 0.01) {
    const cv::Vec3d d = m.position(t) - cv::Vec3d(20, -10, 700);
    x_max = std::max(x_max, d[0]);
    y_max = std::max(y_max, d[1]);
  }
  EXPECT_NEAR(x_max, 150, 1);
  EXPECT_NEAR(y_max, 75, 1);
  EXPECT_NEAR(meanSpeed(m, 20), 100, 3);
}

TEST(SimTargetMotion, RandomWalkIsBoundedSmoothMovingAndDeterministic) {
  const TargetMotion a(path(SimMotion::RandomWalk), 5), b(path(SimMotion::RandomWalk), 5);
  const TargetMotion other(path(SimMotion::RandomWalk), 6);
  double travelled = 0, worst_jump = 0, x_low = 1e9, x_high = -1e9, z_low = 1e9, z_high = -1e9;
  cv::Vec3d last = a.position(0);
  bool differs = false;
  for (double t = 0.01; t < 120; t += 0.01) {
    const cv::Vec3d p = a.position(t);
    EXPECT_EQ(p, b.position(t));
    differs = differs || cv::norm(p - other.position(t)) > 1;
    EXPECT_LE(std::abs(p[0]), TargetMotion::kWalkHalfWidthMm);
    EXPECT_LE(std::abs(p[1]), TargetMotion::kWalkHalfHeightMm);
    EXPECT_GE(p[2], TargetMotion::kWalkNearMm);
    EXPECT_LE(p[2], TargetMotion::kWalkFarMm);
    worst_jump = std::max(worst_jump, cv::norm(p - last));
    travelled += cv::norm(p - last);
    x_low = std::min(x_low, p[0]), x_high = std::max(x_high, p[0]);
    z_low = std::min(z_low, p[2]), z_high = std::max(z_high, p[2]);
    last = p;
  }
  EXPECT_TRUE(differs);
  EXPECT_LT(worst_jump, 5.0);      // under 500 mm/s at any instant: no jumps
  EXPECT_GT(travelled / 120, 50);  // slow, but it moves
  EXPECT_LT(travelled / 120, 200);
  EXPECT_GT(x_high - x_low, 200);  // and it wanders over the box
  EXPECT_GT(z_high - z_low, 300);
}

TEST(SimTargetMotion, QueriesInAnyOrderAgree) {
  const TargetMotion forward(path(SimMotion::RandomWalk), 9),
      backward(path(SimMotion::RandomWalk), 9);
  const cv::Vec3d late = backward.position(60);
  for (double t = 0; t <= 60; t += 0.5) forward.position(t);
  EXPECT_EQ(forward.position(60), late);
}

TEST(SimTargetMotion, PlaceFixesTheTargetAndSetMotionRestartsThePath) {
  TargetMotion m(path(SimMotion::Circle), 1);
  m.place({-50, 30, 900});
  EXPECT_EQ(m.config().motion, SimMotion::Fixed);
  EXPECT_EQ(m.position(12.3), cv::Vec3d(-50, 30, 900));
  m.setMotion(path(SimMotion::Line), 10.0);
  EXPECT_NEAR(cv::norm(m.position(10.0) - cv::Vec3d(20, -10, 700)), 0, 1e-9);
  EXPECT_NEAR(m.position(11.5)[0], 170, 1e-9);
  EXPECT_EQ(TargetMotion::motionName(SimMotion::FigureEight), "figure_eight");
  EXPECT_EQ(TargetMotion::motionName(SimMotion::RandomWalk), "random_walk");
}

}  // namespace
}  // namespace vergence::sim

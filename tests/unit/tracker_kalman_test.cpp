// The face track's Kalman filter and search window: prediction, shift, window and sizes.
#include <gtest/gtest.h>

#include "vergence/vision/face_kalman.hpp"
#include "vergence/vision/face_tracker.hpp"

namespace vergence::vision {
namespace {

TEST(FaceKalman, LearnsAConstantVelocityAndPredictsAhead) {
  FaceKalman kalman;
  const double dt = 1.0 / 30;
  kalman.initialise({100, 200}, 80, 0);
  for (int i = 1; i <= 30; ++i) {
    kalman.predictTo(i * dt);
    kalman.correct({100 + 60.0 * i * dt, 200 - 30.0 * i * dt}, 80);
  }
  EXPECT_NEAR(kalman.velocity().x, 60, 6);
  EXPECT_NEAR(kalman.velocity().y, -30, 6);
  kalman.predictTo(1.5);
  EXPECT_NEAR(kalman.centre().x, 100 + 60 * 1.5, 4);
  EXPECT_NEAR(kalman.centre().y, 200 - 30 * 1.5, 4);
}

TEST(FaceKalman, UncertaintyGrowsWithoutMeasurementsAndShrinksWithThem) {
  FaceKalman kalman;
  kalman.initialise({320, 240}, 60, 0);
  for (int i = 1; i <= 10; ++i) {
    kalman.predictTo(i / 30.0);
    kalman.correct({320, 240}, 60);
  }
  const double settled = kalman.centreSigma().x;
  kalman.predictTo(1.0);
  EXPECT_GT(kalman.centreSigma().x, 3 * settled);
}

TEST(FaceKalman, ShiftMovesTheStateAndWidensIt) {
  FaceKalman kalman;
  kalman.initialise({320, 240}, 60, 0);
  const double before = kalman.centreSigma().x;
  kalman.shift({-150, 20}, 5);
  EXPECT_DOUBLE_EQ(kalman.centre().x, 170);
  EXPECT_DOUBLE_EQ(kalman.centre().y, 260);
  EXPECT_GT(kalman.centreSigma().x, before);
}

TEST(FaceTracker, WindowHoldsTheWholeFaceAndNoMore) {
  const FacePrediction p{{320, 240}, 100, {4, 4}, 5};
  const cv::Rect window = FaceTracker::windowFor(p, {640, 480});
  EXPECT_TRUE(window.contains({270, 190}));
  EXPECT_TRUE(window.contains({369, 289}));
  EXPECT_LT(window.area(), 640 * 480 / 4);  // the point of tracking: a small search
}

TEST(FaceTracker, WindowIsClippedToTheFrame) {
  const FacePrediction p{{10, 10}, 100, {4, 4}, 5};
  const cv::Rect window = FaceTracker::windowFor(p, {640, 480});
  EXPECT_EQ(window.x, 0);
  EXPECT_EQ(window.y, 0);
}

TEST(FaceTracker, SizeRangeCoversAScaleStepEachWayButNotEverySize) {
  const FacePrediction p{{320, 240}, 100, {4, 4}, 2};
  const auto [low, high] = FaceTracker::sizeRangeFor(p);
  EXPECT_LE(low, 91);
  EXPECT_GE(high, 110);
  EXPECT_GT(low, 50);
  EXPECT_LT(high, 200);
}

TEST(FaceTracker, AHugeUncertaintyStillGivesAWindowInsideTheFrame) {
  const FacePrediction p{{1e7, -1e7}, 80, {1e8, 1e8}, 1e6};
  const cv::Rect window = FaceTracker::windowFor(p, {640, 480});
  EXPECT_TRUE((window & cv::Rect(0, 0, 640, 480)) == window);
  const auto [low, high] = FaceTracker::sizeRangeFor(p);
  EXPECT_GE(low, 1);
  EXPECT_LE(high, 100000);
}

}  // namespace
}  // namespace vergence::vision

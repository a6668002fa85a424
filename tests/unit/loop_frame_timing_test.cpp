// A frame's place against the head's moves: at rest, mid-move with an uncertainty from the
// joints' speed, and never at rest when its exposure time is too uncertain to tell.
#include <gtest/gtest.h>

#include "vergence/loop/frame_timing.hpp"

namespace vergence::loop {
namespace {

control::SettleModel movedAt(double time_s, int delta_qus) {
  control::SettleModel model(defaultServos(), 0.04);
  rig::JointPositions p{5984, 5984, 5984, 5984};
  model.reset(p, 0.0);
  p[2] += delta_qus;
  model.commanded(p, time_s);
  return model;
}

TEST(FrameTiming, AnExactFrameBeforeOrLongAfterAMoveIsAtRest) {
  const auto model = movedAt(1.0, 448);  // 10 degrees: 20 ms of slew
  EXPECT_TRUE(frameMotion(model, {0.9, 0}).at_rest);
  const FrameMotion after = frameMotion(model, {1.2, 0});
  EXPECT_TRUE(after.at_rest);
  EXPECT_NEAR(after.position_qus[2], 5984 + 448, 1e-9);
  EXPECT_EQ(after.sigma_qus[2], 0);
}

TEST(FrameTiming, AFrameMidMoveIsPlacedOnTheMoveWithItsSpeedAsUncertainty) {
  const auto model = movedAt(1.0, 448);
  const FrameMotion mid = frameMotion(model, {1.01, 0});
  EXPECT_FALSE(mid.at_rest);
  EXPECT_NEAR(mid.position_qus[2], 5984 + 224, 1);
  // Within the model's 10 ms of jitter either way the horn covers the whole move.
  EXPECT_NEAR(mid.sigma_qus[2], 224, 1);
  EXPECT_NEAR(mid.speed_qus_s[2], 500 * 44.8, 1);
  EXPECT_EQ(mid.sigma_qus[0], 0);  // pan did not move
  // Settled on the target but inside the settle margin: placed exactly, not yet at rest.
  const FrameMotion settling = frameMotion(model, {1.05, 0});
  EXPECT_FALSE(settling.at_rest);
  EXPECT_NEAR(settling.position_qus[2], 5984 + 448, 1e-9);
  EXPECT_NEAR(settling.sigma_qus[2], 0, 1e-9);
}

TEST(FrameTiming, AnUncertainExposureIsNotAtRestWhateverItsStampSays) {
  const auto model = movedAt(1.0, 448);
  // Stamped at its arrival 0.2 s after the move, latency unknown (0.25 s either way).
  const FrameMotion late = frameMotion(model, {1.2, 0.25});
  EXPECT_FALSE(late.at_rest);
  EXPECT_NEAR(late.sigma_qus[2], 224, 1);
  EXPECT_TRUE(frameMotion(model, {1.4, 0.25}).at_rest);
}

TEST(FrameTiming, BothEyesStampsAndTheirSkewMakeTheWindow) {
  const ExposureWindow w = exposureOf(1.0, 0.005, 1.02, 0.01);
  EXPECT_NEAR(w.exposure_s, 1.01, 1e-12);
  EXPECT_NEAR(w.uncertainty_s, 0.02, 1e-12);
}

}  // namespace
}  // namespace vergence::loop

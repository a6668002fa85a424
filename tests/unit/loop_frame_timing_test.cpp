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

// The model's own error: where a horn kSlowestServoFactor times slower than configured would be.
// A frame the model places on the target inside the settle margin is not certain then.
TEST(FrameTiming, ASlowerHornsLagIsTheModelsErrorAndWidensThePose) {
  const auto model = movedAt(1.0, 448);  // 20 ms of slew at the configured 500 deg/s
  const FrameMotion settling = frameMotion(model, {1.05, 0});
  ASSERT_FALSE(settling.at_rest);
  // 50 ms in, a horn four times slower has covered 12.5 ms of the 20: 5/8 of the way.
  EXPECT_NEAR(settling.model_error_qus[2], 448 * (1 - 12.5 / 20), 1);
  EXPECT_EQ(settling.model_error_qus[0], 0);  // pan did not move
  EXPECT_EQ(frameMotion(model, {1.2, 0}).model_error_qus[2], 0);

  Config config;
  const auto context = control::ControlContext::fromConfig(config);
  const ExposurePose pose = exposurePose(context, settling);
  EXPECT_TRUE(pose.moving);
  EXPECT_NEAR(pose.angles.left_deg, context.angleOf(Joint::Left, 5984 + 448), 1e-9);
  EXPECT_NEAR(pose.sigma_deg[2],
              (settling.sigma_qus[2] + settling.model_error_qus[2] + 0.5) /
                  context.qusPerDegree(Joint::Left),
              1e-9);
  // At rest the angles are exact.
  const ExposurePose rest = exposurePose(context, frameMotion(model, {1.2, 0}));
  EXPECT_FALSE(rest.moving);
  EXPECT_EQ(rest.sigma_deg[2], 0);
}

TEST(FrameTiming, BothEyesStampsAndTheirSkewMakeTheWindow) {
  const ExposureWindow w = exposureOf(1.0, 0.005, 1.02, 0.01);
  EXPECT_NEAR(w.exposure_s, 1.01, 1e-12);
  EXPECT_NEAR(w.uncertainty_s, 0.02, 1e-12);
}

}  // namespace
}  // namespace vergence::loop

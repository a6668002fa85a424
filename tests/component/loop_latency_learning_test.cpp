// The loop learns its cameras' latency from its own moves (loop/latency_learner.hpp): on the
// simulated rig with arrival stamps only, a latency nobody told it is found on the safe side
// within a few fixations, and the head then follows a moving face about as well as when told.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "loop_test_support.hpp"
#include "vergence/experiment/fixation.hpp"

namespace vergence::loop {
namespace {

using experiment::fixateOn;
using testing::SimLoop;
using testing::steppedConfig;

Config arrivalStamped(double true_latency_ms, std::optional<double> told_ms = std::nullopt,
                      const std::string& mode = "geometric") {
  Config config = steppedConfig(100, mode);
  config.sim.latency_ms = true_latency_ms;
  config.sim.stamp_exposure = false;
  config.cameras.left_latency_ms = config.cameras.right_latency_ms = told_ms;
  return config;
}

// Three fixations at different places: a dozen moves of each eye.
void fixateAround(SimLoop& sim) {
  for (const cv::Vec3d& p : {cv::Vec3d(0, 0, 600), cv::Vec3d(120, -40, 450), cv::Vec3d(-90, 30, 800)}) {
    ASSERT_TRUE(fixateOn(sim.loop, *sim.rig, p, 900).converged) << p;
  }
}

TEST(LoopLatencyLearning, ALatencyNobodyToldIsLearntOnTheSafeSide) {
  for (const double latency_ms : {0.0, 50.0, 150.0}) {
    SimLoop sim(arrivalStamped(latency_ms));
    EXPECT_EQ(sim.loop.status().cameras.left.latency_origin, rig::LatencyOrigin::Unknown);
    fixateAround(sim);
    const rig::StereoCameraStatus cameras = sim.loop.status().cameras;
    for (const rig::CameraState* camera : {&cameras.left, &cameras.right}) {
      ASSERT_EQ(camera->latency_origin, rig::LatencyOrigin::Measured) << latency_ms;
      ASSERT_TRUE(camera->latency_s);
      const double learnt_ms = 1000 * *camera->latency_s;
      std::printf("true %.0f ms: learnt %.1f ms\n", latency_ms, learnt_ms);
      // Never short (a frame exposed during a move would pass for a still one); at most about
      // a frame long (the frame clock's phase at the commands, which a stepped loop never varies).
      EXPECT_GE(learnt_ms, latency_ms);
      EXPECT_LE(learnt_ms, latency_ms + 50);
      EXPECT_LT(camera->timing_uncertainty_s, 0.01);
    }
    // The status says what the value rests on: the agreeing moves and their range, whose top
    // is what was applied.
    const loop::LoopStatus status = sim.loop.status();
    for (int eye = 0; eye < 2; ++eye) {
      const loop::LatencyLearningStatus& l = status.latency_learning[eye];
      const rig::CameraState& camera = eye == 0 ? status.cameras.left : status.cameras.right;
      EXPECT_TRUE(l.learning);
      EXPECT_GE(l.agreeing, 3u);
      EXPECT_LE(l.agreeing, l.moves);
      ASSERT_TRUE(l.low_ms && l.high_ms && l.applied_ms);
      EXPECT_LE(*l.low_ms, *l.high_ms);
      ASSERT_TRUE(camera.latency_s);
      EXPECT_DOUBLE_EQ(*l.applied_ms, 1000 * *camera.latency_s);
    }
  }
}

TEST(LoopLatencyLearning, AToldLatencyAndExactStampsAreLeftAlone) {
  SimLoop told(arrivalStamped(100, 120.0));
  fixateAround(told);
  EXPECT_EQ(told.loop.status().cameras.left.latency_origin, rig::LatencyOrigin::Configured);
  EXPECT_DOUBLE_EQ(*told.loop.status().cameras.left.latency_s, 0.120);
  EXPECT_FALSE(told.loop.status().latency_learning[0].learning);
  EXPECT_FALSE(told.loop.status().latency_learning[0].applied_ms);
  // Timed against the moves all the same, and 20 ms long is within what they allow.
  EXPECT_TRUE(told.loop.status().latency_learning[0].checking);
  EXPECT_FALSE(told.loop.status().latency_learning[0].contradicted);
  EXPECT_TRUE(told.loop.status().latency_learning[0].confirmed);

  Config exact = steppedConfig(100, "geometric");  // the simulator's exposure stamps
  exact.sim.latency_ms = 100;
  SimLoop simulated(exact);
  fixateAround(simulated);
  EXPECT_EQ(simulated.loop.status().cameras.left.latency_origin, rig::LatencyOrigin::Unknown);
  EXPECT_FALSE(simulated.loop.status().cameras.left.latency_s);
}

// A configured latency the moves contradict is replaced by theirs, and the status keeps what
// was configured. A camera that stamps its exposure, told 150 ms more: the stamps stand alone.
// A camera stamped on arrival 100 ms late, told 250 (the safe side, but no frame taken while
// moving is used) or 40 (too short: believed, the head hunted on stale frames and its moves came
// too fast for any to be timed): the learner takes it over. Until then the value is doubted.
TEST(LoopLatencyLearning, AConfiguredLatencyTheMovesContradictIsReplacedByTheirs) {
  Config exact = steppedConfig(100, "geometric");
  exact.sim.latency_ms = 100;  // stamped at the exposure: nothing beyond the stamp
  exact.cameras.left_latency_ms = exact.cameras.right_latency_ms = 150.0;
  SimLoop sim(exact);
  fixateAround(sim);
  LoopStatus status = sim.loop.status();
  for (int eye = 0; eye < 2; ++eye) {
    const LatencyLearningStatus& l = status.latency_learning[eye];
    const rig::CameraState& camera = eye == 0 ? status.cameras.left : status.cameras.right;
    EXPECT_TRUE(l.contradicted) << eye;
    ASSERT_TRUE(l.replaced_configured_ms) << eye;
    EXPECT_DOUBLE_EQ(*l.replaced_configured_ms, 150.0) << eye;
    ASSERT_TRUE(l.high_ms) << eye;
    EXPECT_LT(*l.high_ms, 60) << "the moves put it near the stamp: " << eye;
    EXPECT_EQ(camera.latency_origin, rig::LatencyOrigin::Measured) << eye;
    ASSERT_TRUE(camera.latency_s) << eye;
    EXPECT_DOUBLE_EQ(*camera.latency_s, 0.0) << eye;
  }

  for (const double told_ms : {250.0, 40.0}) {
  SimLoop arrival(arrivalStamped(100, told_ms));
  EXPECT_FALSE(arrival.loop.status().latency_learning[0].confirmed);
  fixateAround(arrival);  // five moves of each eye agreeing take two rounds
  fixateAround(arrival);
  status = arrival.loop.status();
  for (int eye = 0; eye < 2; ++eye) {
    const LatencyLearningStatus& l = status.latency_learning[eye];
    const rig::CameraState& camera = eye == 0 ? status.cameras.left : status.cameras.right;
    ASSERT_TRUE(l.replaced_configured_ms) << told_ms << " " << eye;
    EXPECT_DOUBLE_EQ(*l.replaced_configured_ms, told_ms) << eye;
    EXPECT_TRUE(l.learning) << "the learner's from then on: " << eye;
    ASSERT_TRUE(camera.latency_s) << eye;
    EXPECT_GE(*camera.latency_s, 0.100) << eye;
    EXPECT_LE(*camera.latency_s, 0.150) << eye;
    EXPECT_LT(camera.timing_uncertainty_s, 0.01) << eye;
  }
  }
}

// The figure-eight (300 x 150 mm at 600 mm, 100 mm/s, 12 s) after the fixations, RMS px per eye.
double figureEightRms(SimLoop& sim) {
  sim.rig->setTargetMotion(testing::figureEightAt600());
  double sum2 = 0;
  const int frames = static_cast<int>(12 * sim.config.cameras.fps);
  for (int i = 0; i < frames; ++i) {
    EXPECT_TRUE(sim.loop.step(1.0));
    const rig::SimulationState s = sim.rig->simulationState();
    for (geometry::Eye eye : {geometry::Eye::Left, geometry::Eye::Right}) {
      const auto p = sim.rig->renderer().project(s.physical, eye, s.target_mm);
      const double e = p ? std::hypot(p->x - sim.config.cameras.width / 2.0, p->y - sim.config.cameras.height / 2.0) : 1e3;
      sum2 += e * e;
    }
  }
  return std::sqrt(sum2 / (2.0 * frames));
}

TEST(LoopLatencyLearning, AHeadThatLearntItsLatencyFollowsAsWellAsOneThatWasTold) {
  for (const double latency_ms : {150.0}) {
    SimLoop learnt(arrivalStamped(latency_ms));
    fixateAround(learnt);
    SimLoop told(arrivalStamped(latency_ms, latency_ms));
    fixateAround(told);
    const double rms_learnt = figureEightRms(learnt), rms_told = figureEightRms(told);
    // Told right, the moves bear it out (doubted until then, as if unknown).
    for (int eye = 0; eye < 2; ++eye) EXPECT_TRUE(told.loop.status().latency_learning[eye].confirmed);
    std::printf("latency %.0f ms, figure-eight RMS: learnt %.1f px, told %.1f px\n", latency_ms,
                rms_learnt, rms_told);
    // The learnt latency is up to a frame long (the loop waits a frame more after each move);
    // unknown, it waits a third of a second, and the RMS is two to three times the told one.
    EXPECT_LE(rms_learnt, 1.5 * rms_told + 2) << latency_ms;
  }
}

// With its latency learnt, a camera's exposure is known to within the window its moves agree
// on, and pursuit measures the frames taken while the horns move against the poses predicted
// over that window, instead of waiting a latency after every command for one at rest. A
// latency only told, on arrival stamps, gives no such window: that head still waits, and is
// the baseline here.
TEST(LoopLatencyLearning, PursuitMeasuresFramesTakenWhileMovingOnceTheLatencyIsLearnt) {
  for (const double latency_ms : {50.0, 150.0}) {
    SimLoop learnt(arrivalStamped(latency_ms, std::nullopt, "pursuit"));
    fixateAround(learnt);
    const loop::LoopStatus before = learnt.loop.status();
    ASSERT_EQ(before.cameras.left.latency_origin, rig::LatencyOrigin::Measured) << latency_ms;
    const double rms_learnt = figureEightRms(learnt);
    const loop::LoopStatus after = learnt.loop.status();
    const double received = static_cast<double>(after.frames_received - before.frames_received);
    const double measured = static_cast<double>(after.frame - before.frame);
    const double moving = static_cast<double>(after.frames_moving - before.frames_moving);

    SimLoop told(arrivalStamped(latency_ms, latency_ms, "pursuit"));
    fixateAround(told);
    const std::uint64_t told_moving = told.loop.status().frames_moving;
    const double rms_told = figureEightRms(told);
    std::printf("latency %.0f ms, pursuit, learnt: %.0f %% of frames measured, %.0f %% while "
                "moving, figure-eight RMS %.1f px; told: RMS %.1f px\n",
                latency_ms, 100 * measured / received, 100 * moving / received, rms_learnt,
                rms_told);
    // Waiting for rest measured 13-20 % of the frames (the seed-like head, vergence-experiment).
    EXPECT_GE(measured, 0.85 * received) << latency_ms;
    EXPECT_GE(moving, 0.75 * received) << latency_ms;
    EXPECT_EQ(told.loop.status().frames_moving, told_moving) << latency_ms;
    EXPECT_LE(rms_learnt, 0.8 * rms_told) << latency_ms;
  }
}

}  // namespace
}  // namespace vergence::loop

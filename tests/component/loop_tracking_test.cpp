// Following a moving face on the simulated rig (stepped): a figure-eight at 600 mm, and a
// target that leaves every view and comes back.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "loop_test_support.hpp"
#include "vergence/experiment/fixation.hpp"

namespace vergence::loop {
namespace {

using experiment::FixationResult;
using experiment::fixateOn;

using testing::SimLoop;
using testing::steppedConfig;

// The true face centre's distance from an eye's image centre, from the ground truth.
double trueOffsetPx(const SimLoop& sim, geometry::Eye eye) {
  const rig::SimulationState s = sim.rig->simulationState();
  const auto p = sim.rig->renderer().project(s.physical, eye, s.target_mm);
  if (!p) return 1e9;
  return std::hypot(p->x - sim.config.cameras.width / 2.0, p->y - sim.config.cameras.height / 2.0);
}

void followFigureEight(const std::string& mode, double max_offset_px) {
  SimLoop sim(steppedConfig(100, mode));
  // First convergence on the path's centre (where it starts), then the target moves.
  ASSERT_TRUE(fixateOn(sim.loop, *sim.rig, {0, 0, 600}).converged);
  sim.rig->setTargetMotion(testing::figureEightAt600());
  double worst = 0, sum2 = 0;
  const int frames = static_cast<int>(20 * sim.config.cameras.fps);
  for (int i = 0; i < frames; ++i) {
    ASSERT_TRUE(sim.loop.step(1.0));
    for (geometry::Eye eye : {geometry::Eye::Left, geometry::Eye::Right}) {
      const double offset = trueOffsetPx(sim, eye);
      worst = std::max(worst, offset);
      sum2 += offset * offset;
    }
  }
  const double rms = std::sqrt(sum2 / (2.0 * frames));
  const LoopStatus s = sim.loop.status();
  std::printf("%s figure-eight 300x150 mm at 600 mm, 100 mm/s, 20 s: RMS %.2f px, worst %.2f px, "
              "fixations %llu, frames skipped settling %llu of %llu\n",
              mode.c_str(), rms, worst, static_cast<unsigned long long>(s.fixations),
              static_cast<unsigned long long>(s.frames_skipped_settling),
              static_cast<unsigned long long>(s.frame));
  EXPECT_LE(worst, max_offset_px);
  EXPECT_EQ(s.target, "tracking");
}

TEST(LoopTracking, GeometricFollowsAFigureEightWithin20Px) { followFigureEight("geometric", 20); }

// The seed says of gradual vergence that it "will constantly chase a moving target": at its
// default gain (1 qus/px) it lags by tens of pixels at 100 mm/s but never loses the face.
// Gradual's small steps down each arrive from below (two moves): worst 65.5 px measured.
TEST(LoopTracking, GradualChasesAFigureEightWithoutLosingIt) { followFigureEight("gradual", 70); }

TEST(LoopTracking, ATargetThatLeavesIsReportedLostAndReacquired) {
  SimLoop sim(steppedConfig(100, "geometric"));
  ASSERT_TRUE(fixateOn(sim.loop, *sim.rig, {0, 0, 600}).converged);
  // Far to the side, beyond what pan and the field of view can reach.
  sim.rig->placeTarget({2000, 0, 80});
  bool lost = false;
  for (int i = 0; i < 120 && !lost; ++i) {
    sim.loop.step(1.0);
    lost = sim.loop.status().target == "lost";
  }
  ASSERT_TRUE(lost);
  EXPECT_FALSE(sim.loop.status().converged);
  // Back where it can be seen: the sweep finds it and the head fixates again.
  const FixationResult back = fixateOn(sim.loop, *sim.rig, {60, -30, 700}, 600);
  ASSERT_TRUE(back.converged);
  EXPECT_EQ(sim.loop.status().target, "tracking");
  ASSERT_TRUE(back.depth_mm);
  EXPECT_NEAR(*back.depth_mm, 700, 10);
  std::printf("re-acquired after %d frames\n", back.frames);
}

}  // namespace
}  // namespace vergence::loop

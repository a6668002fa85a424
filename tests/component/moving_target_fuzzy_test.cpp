// Issue 11's moving-target protocol runs fuzzy mode like the others (the runner takes every
// automatic mode from the controller factory): the step from 150 to 30 cm and a shortened
// slow figure-eight, scored against the simulation's truth.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "loop_test_support.hpp"
#include "vergence/control/controller_factory.hpp"
#include "vergence/experiment/moving_target.hpp"

namespace vergence::experiment {
namespace {

MovingResult run(const MovingScenario& scenario) {
  loop::testing::SimLoop sim(loop::testing::steppedConfig(100, "geometric"));
  SteppedObserver observer(sim.loop);
  MovingResult r = runMovingScenario(sim.loop, observer, *sim.rig, sim.rig->clock(), "fuzzy",
                                     scenario, {sim.rig->cameras().width(), sim.rig->cameras().height()});
  std::printf("%s", movingTable({r}).c_str());
  return r;
}

MovingScenario scenarioNamed(const std::string& prefix) {
  for (const MovingScenario& s : movingScenarios()) {
    if (s.name.rfind(prefix, 0) == 0) return s;
  }
  ADD_FAILURE() << "no scenario " << prefix;
  return {};
}

TEST(MovingTargetFuzzy, FuzzyIsOneOfTheModesTheProtocolRuns) {
  const auto modes = control::controllerModes();
  EXPECT_NE(std::find(modes.begin(), modes.end(), "fuzzy"), modes.end());
}

// Measured (ideal head): RMS 6.4 / 7.2 px, 0.17 s of the 5 s off the target, 1.8 commands/s.
TEST(MovingTargetFuzzy, FollowsTheStepFrom150To30Cm) {
  const MovingResult r = run(scenarioNamed("step"));
  ASSERT_TRUE(r.acquired) << r.error;
  EXPECT_TRUE(r.error.empty()) << r.error;
  EXPECT_LT(std::max(r.rms_px[0], r.rms_px[1]), 12.0);
  EXPECT_LT(r.time_lost_s, 0.6);
  EXPECT_EQ(r.frames_out_of_view, 0);
}

// Measured over the full 20 s (ideal head): RMS 5.3 / 5.4 px, worst 14.1 px, 0.57 s off the
// target; geometric mode 5.6 px, 1.03 s. Six seconds keep the suite short.
TEST(MovingTargetFuzzy, FollowsTheSlowFigureEight) {
  MovingScenario scenario = scenarioNamed("figure-eight 100");
  scenario.duration_s = 6;
  const MovingResult r = run(scenario);
  ASSERT_TRUE(r.acquired) << r.error;
  EXPECT_TRUE(r.error.empty()) << r.error;
  EXPECT_LT(std::max(r.rms_px[0], r.rms_px[1]), 9.0);
  EXPECT_LT(std::max(r.worst_px[0], r.worst_px[1]), 25.0);
  EXPECT_LT(r.time_lost_s, 1.5);
  EXPECT_LT(r.depth_rms_mm, 10.0);
}

}  // namespace
}  // namespace vergence::experiment

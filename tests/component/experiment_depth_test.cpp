// The depth-experiment runner on the simulated rig with short lists: the placements follow the
// pre-position rule, readings follow each mode's rule, and the same runner follows a loop that
// runs on its own thread; a stop or a mode switched by someone else ends it with the reason.
#include <gtest/gtest.h>

#include <thread>

#include "loop_test_support.hpp"
#include "vergence/experiment/depth_experiment.hpp"
#include "vergence/experiment/depth_summary.hpp"

namespace vergence::experiment {
namespace {

using loop::testing::SimLoop;
using loop::testing::steppedConfig;

// Places through the simulation and remembers every placement's distance.
class RecordingPlacer final : public TargetPlacer {
 public:
  explicit RecordingPlacer(rig::SimulationControl& sim) : inner_(sim) {}
  bool place(const cv::Vec3d& point_mm, std::stop_token stop) override {
    placed.push_back(point_mm[2]);
    EXPECT_EQ(point_mm[0], 0);
    EXPECT_EQ(point_mm[1], 0);
    return inner_.place(point_mm, stop);
  }
  std::vector<double> placed;

 private:
  SimulatedPlacer inner_;
};

DepthExperimentOptions shortList(const std::string& mode, std::vector<double> distances_mm,
                                 int samples) {
  DepthExperimentOptions options;
  options.mode = mode;
  options.distances_mm = std::move(distances_mm);
  options.samples = samples;
  return options;
}

TEST(ExperimentDepth, GeometricShortListFollowsThePrePositionRuleAndReadsAfterTheFixation) {
  SimLoop sim(steppedConfig(100, "gradual"));  // the runner switches the mode itself
  SteppedObserver observer(sim.loop);
  RecordingPlacer placer(*sim.rig);
  Bench bench{sim.loop, observer, placer, sim.rig->clock()};
  std::vector<DepthProgress> progress;
  DepthCallbacks callbacks;
  callbacks.progress = [&](const DepthProgress& p) { progress.push_back(p); };
  const DepthExperimentResult r =
      runDepthExperiment(bench, shortList("geometric", {250, 400, 700, 1200}, 1), {}, callbacks);
  ASSERT_TRUE(r.complete) << r.error;
  // Reversed list first (120, 70, 40 cm); 25 cm would be too close, so 120 cm, which is the
  // last test distance itself: that one is reached from the sample before.
  EXPECT_EQ(placer.placed, (std::vector<double>{1200, 250, 700, 400, 400, 700, 1200}));
  ASSERT_EQ(r.trials.size(), 4u);
  for (const DepthTrial& t : r.trials) {
    ASSERT_TRUE(t.result.converged) << t.true_mm << ": " << t.result.failure;
    ASSERT_TRUE(t.result.depth_mm);
    // The seed's geometric reading: after a fixation command, whether or not it hit exactly.
    EXPECT_GE(t.result.fixations, 1u) << t.true_mm;
    EXPECT_GT(t.result.moves[2] + t.result.moves[3], 0u) << t.true_mm;
    EXPECT_GT(t.result.time_s, 0) << t.true_mm;
    EXPECT_NEAR(*t.result.depth_mm, t.true_mm, 0.02 * t.true_mm);
  }
  const DepthSummary s = summarise(r, sim.config, "ideal");
  EXPECT_EQ(s.failures, 0);
  EXPECT_LT(s.equation_5_1_cm, 0.5);
  // The seed's own samples at these four distances give its figure for them.
  ASSERT_TRUE(s.seed_equation_5_1_cm);
  EXPECT_FALSE(s.seed_list);
  EXPECT_GT(*s.seed_equation_5_1_cm, 1.0);
  ASSERT_FALSE(progress.empty());
  EXPECT_EQ(progress.back().phase, "done");
  EXPECT_EQ(progress.back().trials_done, 4u);
}

TEST(ExperimentDepth, GradualReadsOnlyAfterConvergence) {
  SimLoop sim(steppedConfig(250, "geometric"));
  SteppedObserver observer(sim.loop);
  SimulatedPlacer placer(*sim.rig);
  Bench bench{sim.loop, observer, placer, sim.rig->clock()};
  const DepthExperimentResult r = runDepthExperiment(bench, shortList("gradual", {350, 800}, 1));
  ASSERT_TRUE(r.complete) << r.error;
  ASSERT_EQ(r.trials.size(), 2u);
  for (const DepthTrial& t : r.trials) {
    ASSERT_TRUE(t.result.converged) << t.true_mm << ": " << t.result.failure;
    EXPECT_TRUE(t.result.on_target) << t.true_mm;
    EXPECT_EQ(t.result.fixations, 0u);  // gradual steps, no geometric fixation
    EXPECT_NEAR(*t.result.depth_mm, t.true_mm, 0.02 * t.true_mm);
  }
  EXPECT_EQ(sim.loop.status().mode, "gradual");
}

TEST(ExperimentDepth, FollowsALoopRunningOnItsOwnThreadWithoutSteppingIt) {
  SimLoop sim(steppedConfig(100, "geometric"));
  sim.loop.start();  // the loop thread runs every cycle; the runner only watches its statuses
  LiveObserver observer(sim.loop);
  SimulatedPlacer placer(*sim.rig);
  Bench bench{sim.loop, observer, placer, sim.rig->clock()};
  const DepthExperimentResult r = runDepthExperiment(bench, shortList("geometric", {450, 900}, 1));
  sim.loop.stop();
  ASSERT_TRUE(r.complete) << r.error;
  ASSERT_EQ(r.trials.size(), 2u);
  for (const DepthTrial& t : r.trials) {
    ASSERT_TRUE(t.result.depth_mm) << t.true_mm << ": " << t.result.failure;
    EXPECT_NEAR(*t.result.depth_mm, t.true_mm, 0.02 * t.true_mm);
  }
  EXPECT_EQ(r.missed_statuses, 0u);
}

TEST(ExperimentDepth, AStopEndsItWithTheTrialsSoFar) {
  SimLoop sim(steppedConfig(100, "geometric"));
  SteppedObserver observer(sim.loop);
  SimulatedPlacer placer(*sim.rig);
  Bench bench{sim.loop, observer, placer, sim.rig->clock()};
  std::stop_source stop;
  DepthCallbacks callbacks;
  callbacks.trial = [&](const DepthTrial&) { stop.request_stop(); };
  const DepthExperimentResult r = runDepthExperiment(
      bench, shortList("geometric", {400, 800, 1200}, 2), stop.get_token(), callbacks);
  EXPECT_FALSE(r.complete);
  EXPECT_EQ(r.error, "stopped");
  EXPECT_EQ(r.trials.size(), 1u);
}

TEST(ExperimentDepth, AModeSwitchedBySomeoneElseEndsIt) {
  SimLoop sim(steppedConfig(100, "geometric"));
  SteppedObserver observer(sim.loop);
  SimulatedPlacer placer(*sim.rig);
  Bench bench{sim.loop, observer, placer, sim.rig->clock()};
  DepthCallbacks callbacks;
  callbacks.trial = [&](const DepthTrial&) { sim.loop.setMode("manual"); };
  const DepthExperimentResult r =
      runDepthExperiment(bench, shortList("geometric", {400, 800}, 1), {}, callbacks);
  EXPECT_FALSE(r.complete);
  EXPECT_EQ(r.error, "the mode changed to manual during the experiment");
  EXPECT_EQ(r.trials.size(), 1u);
}

TEST(ExperimentDepth, BadOptionsAreRefusedNamingTheOption) {
  EXPECT_NE(optionsProblem(shortList("manual", {400}, 1)).find("not an automatic mode"),
            std::string::npos);
  EXPECT_NE(optionsProblem(shortList("warp", {400}, 1)).find("warp"), std::string::npos);
  EXPECT_NE(optionsProblem(shortList("geometric", {400}, 0)).find("samples"), std::string::npos);
  EXPECT_NE(optionsProblem(shortList("geometric", {}, 1)).find("distances"), std::string::npos);
  EXPECT_EQ(optionsProblem(shortList("geometric", {400}, 1)), "");
}

}  // namespace
}  // namespace vergence::experiment

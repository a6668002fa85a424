// The seed's depth experiment on the ideal simulated head: 18 distances, 5 samples each,
// each reached from the reversed list's distance, scored by equation 5.1 and the mean
// relative error, for the seed's two baselines (its results: 3.00 cm and 1.50 cm).
#include <gtest/gtest.h>

#include <cstdio>

#include "loop_test_support.hpp"
#include "vergence/loop/experiment.hpp"

namespace vergence::loop {
namespace {

DepthExperimentResult run(double baseline_mm) {
  testing::SimLoop sim(testing::steppedConfig(baseline_mm, "geometric"));
  DepthExperimentResult result = runDepthExperiment(sim.loop, *sim.rig);
  std::printf("geometric, %.0f mm baseline, ideal profile:\n%s", baseline_mm, result.table().c_str());
  return result;
}

TEST(LoopDepthExperiment, Baseline100mm) {
  const DepthExperimentResult r = run(100);
  EXPECT_EQ(r.failures, 0);
  EXPECT_LE(r.equation_5_1_cm, 0.75);
  EXPECT_LE(r.mean_relative_error, 0.01);
}

TEST(LoopDepthExperiment, Baseline250mmIncluding15cmFromOutsideBothViews) {
  const DepthExperimentResult r = run(250);
  EXPECT_EQ(r.failures, 0);
  EXPECT_LE(r.equation_5_1_cm, 0.3);
  EXPECT_LE(r.mean_relative_error, 0.005);
}

}  // namespace
}  // namespace vergence::loop

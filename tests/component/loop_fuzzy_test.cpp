// Fuzzy vergence on the simulated rig (stepped): the eyes converge on a still face at a few
// distances, from parallel and from a dissimilar fixation, and the head reads its depth.
#include <gtest/gtest.h>

#include <cstdio>

#include "loop_test_support.hpp"
#include "vergence/experiment/fixation.hpp"

namespace vergence::loop {
namespace {

using experiment::FixationResult;
using experiment::fixateOn;
using testing::SimLoop;
using testing::steppedConfig;

void report(double distance, const FixationResult& r) {
  std::printf("  %5.0f mm: %s in %3d frames (%.2f s), moves %llu/%llu/%llu/%llu, depth %.1f, "
              "gaze %.1f\n",
              distance, r.converged ? "converged" : r.failure.c_str(), r.frames, r.time_s,
              static_cast<unsigned long long>(r.moves[0]),
              static_cast<unsigned long long>(r.moves[1]),
              static_cast<unsigned long long>(r.moves[2]),
              static_cast<unsigned long long>(r.moves[3]), r.depth_mm.value_or(-1),
              r.seed_depth_mm.value_or(-1));
}

// Each distance from the one before: diverging from 30 cm out to 150 cm, then verging from
// 150 cm to 20 cm and 15 cm. Measured on the ideal head: 9-21 frames, depth within 0.8 mm,
// the point of gaze within 1.8 mm (0.2 %). A controller that stopped a pixel of disparity short
// would leave the gaze 1.5 % off at 100 cm and 3.6 % at 150 cm.
TEST(LoopFuzzy, ConvergesOnAStillFaceAtSeveralDistances) {
  SimLoop sim(steppedConfig(100, "fuzzy"));
  std::printf("fuzzy, ideal head: distance, result, frames, moves pan/tilt/left/right, depth, gaze\n");
  for (double distance : {300.0, 600.0, 1000.0, 1500.0, 200.0, 150.0}) {
    const FixationResult r = fixateOn(sim.loop, *sim.rig, {0, 0, distance}, 600);
    report(distance, r);
    ASSERT_TRUE(r.converged) << distance << ": " << r.failure;
    EXPECT_TRUE(r.on_target) << distance;
    EXPECT_LE(r.frames, 60) << distance;
    ASSERT_TRUE(r.depth_mm && r.seed_depth_mm);
    EXPECT_NEAR(*r.depth_mm, distance, 0.005 * distance);
    // The gaze is the fuzzy controller's own doing: the vergence angles alone (equation 2.2).
    EXPECT_NEAR(*r.seed_depth_mm, distance, 0.01 * distance);
  }
  EXPECT_EQ(sim.loop.status().mode, "fuzzy");
}

// The seed-like head: deadbands, servo scale and offset errors, cameras that differ. Its
// angles are not the nominal ones, so the gaze read from them is not the truth (calibration's
// business); the eyes must still get the face onto both centres.
TEST(LoopFuzzy, ConvergesOnTheSeedLikeHeadToo) {
  Config config = steppedConfig(100, "fuzzy");
  config.sim.profile = "seed-like";
  SimLoop sim(config);
  std::printf("fuzzy, seed-like head:\n");
  for (double distance : {600.0, 1500.0, 300.0}) {
    const FixationResult r = fixateOn(sim.loop, *sim.rig, {0, 0, distance}, 600);
    report(distance, r);
    ASSERT_TRUE(r.converged) << distance << ": " << r.failure;
    EXPECT_TRUE(r.on_target) << distance;
  }
}

}  // namespace
}  // namespace vergence::loop

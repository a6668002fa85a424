// Geometric and gradual vergence on the simulated rig (stepped): fixation at every distance
// of the seed's range from a dissimilar previous one, with the commands it took.
#include <gtest/gtest.h>

#include <cstdio>

#include "loop_test_support.hpp"
#include "vergence/experiment/fixation.hpp"
#include "vergence/experiment/protocol.hpp"

namespace vergence::loop {
namespace {

using experiment::FixationResult;
using experiment::fixateOn;
using experiment::seedDistancesMm;

using testing::SimLoop;
using testing::steppedConfig;

TEST(LoopFixation, GeometricConvergesOnAFaceStraightAhead) {
  SimLoop sim(steppedConfig());
  const FixationResult r = fixateOn(sim.loop, *sim.rig, {0, 0, 600});
  ASSERT_TRUE(r.converged);
  ASSERT_TRUE(r.depth_mm);
  EXPECT_NEAR(*r.depth_mm, 600, 10);
  const LoopStatus s = sim.loop.status();
  EXPECT_EQ(s.mode, "geometric");
  EXPECT_EQ(s.target, "tracking");
  ASSERT_TRUE(s.faces[0] && s.faces[1]);
  std::printf("600 mm from neutral: %d frames, moves left %llu right %llu\n", r.frames,
              static_cast<unsigned long long>(r.moves[2]), static_cast<unsigned long long>(r.moves[3]));
}

// Every distance of the seed's range, each from the reversed list's distance.
void fixateEveryDistance(const std::string& mode, int max_vergence_moves,
                         const std::vector<double>& distances = seedDistancesMm()) {
  SimLoop sim(steppedConfig(100, mode));
  std::printf("%s: distance, previous, frames, moves pan/tilt/left/right, depth\n", mode.c_str());
  for (std::size_t i = 0; i < distances.size(); ++i) {
    const double previous = distances[distances.size() - 1 - i];
    if (previous != distances[i]) {
      ASSERT_TRUE(fixateOn(sim.loop, *sim.rig, {0, 0, previous}).converged);
    }
    const FixationResult r = fixateOn(sim.loop, *sim.rig, {0, 0, distances[i]}, 600);
    std::printf("  %5.0f from %5.0f: %3d frames, moves %llu/%llu/%llu/%llu, depth %.1f\n",
                distances[i], previous, r.frames, static_cast<unsigned long long>(r.moves[0]),
                static_cast<unsigned long long>(r.moves[1]),
                static_cast<unsigned long long>(r.moves[2]),
                static_cast<unsigned long long>(r.moves[3]), r.depth_mm.value_or(-1));
    ASSERT_TRUE(r.converged) << distances[i];
    if (max_vergence_moves > 0) {
      EXPECT_LE(r.moves[2], static_cast<std::uint64_t>(max_vergence_moves)) << distances[i];
      EXPECT_LE(r.moves[3], static_cast<std::uint64_t>(max_vergence_moves)) << distances[i];
    }
    EXPECT_NEAR(*r.depth_mm, distances[i], 0.03 * distances[i]);
  }
}

// Two commands per eye at most; a downward one arrives from below (the deadband leaves every
// eye on the same side), which takes two servo moves: four moves at most.
TEST(LoopFixation, GeometricFixatesEveryDistanceWithAtMostFourMovesPerEye) {
  fixateEveryDistance("geometric", 4);
}

// Gradual takes tens of small steps per fixation: the range's ends and middle keep CI short.
TEST(LoopFixation, GradualGetsThereToo) {
  fixateEveryDistance("gradual", 0, {150, 300, 600, 1000, 1500});
}

}  // namespace
}  // namespace vergence::loop

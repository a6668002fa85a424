// Geometric and gradual vergence on the simulated rig (stepped): fixation at every distance
// of the seed's range from a dissimilar previous one, with the commands it took.
#include <gtest/gtest.h>

#include <cstdio>

#include "loop_test_support.hpp"
#include "vergence/loop/experiment.hpp"

namespace vergence::loop {
namespace {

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

}  // namespace
}  // namespace vergence::loop

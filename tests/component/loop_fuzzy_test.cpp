// Fuzzy vergence on the simulated rig (stepped): the eyes converge on a still face at a few
// distances, from parallel and from a dissimilar fixation, and the head reads its depth.
#include <gtest/gtest.h>

#include <cstdio>

#include <opencv2/imgproc.hpp>

#include "loop_test_support.hpp"
#include "vergence/control/move_planner.hpp"
#include "vergence/experiment/fixation.hpp"
#include "vergence/geometry/triangulation.hpp"
#include "vergence/vision/central_correlation.hpp"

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

// The newest processed frame, as the loop published it.
struct LastFrame final : FrameSink {
  void publish(const rig::StereoFrame& frame, const Annotations& annotations) override {
    if (annotations.processed) last = frame;
  }
  std::optional<rig::StereoFrame> last;
};

cv::Mat grey(const cv::Mat& bgr) {
  cv::Mat out;
  cv::cvtColor(bgr, out, cv::COLOR_BGR2GRAY);
  return out;
}

// No face anywhere in view: the neck holds (no sweep) and the eyes verge from parallel onto the
// room at the image centre, until the central windows match (measured: the wall 3.5 m ahead,
// gaze 3468 mm, the match at -0.2 px).
TEST(LoopFuzzy, WithoutAFaceTheEyesVergeOnWhateverIsAtTheCentre) {
  Config config = steppedConfig(100, "fuzzy");
  config.sim.target.position_mm = {3000, 0, 1000};  // 72 degrees to the side: out of both views
  // Nor any false face in the room's clutter, which the neck would follow (and a full-frame
  // search of every frame would take a minute): only faces taller than the image count.
  config.detector.min_size_px = 600;
  LastFrame sink;
  auto rig = sim::makeSimulatedRig(config);
  ControlLoop loop(config, *rig, &sink);
  for (int i = 0; i < 90; ++i) loop.step(1.0);
  const LoopStatus s = loop.status();
  EXPECT_FALSE(s.faces[0] || s.faces[1]);
  const rig::JointPositions neutral = control::neutralPositions(config.servos);
  EXPECT_EQ(s.servos[0].position_qus, neutral[0]);  // pan
  EXPECT_EQ(s.servos[1].position_qus, neutral[1]);  // tilt
  const auto gaze = geometry::seedDepthFromVergence(config.rig.baseline_mm,
                                                    s.servos[2].angle_deg, s.servos[3].angle_deg);
  ASSERT_TRUE(gaze) << "the eyes are still parallel";
  ASSERT_TRUE(sink.last);
  const auto c = vision::correlateCentres(grey(sink.last->left.image), {320, 240},
                                          grey(sink.last->right.image), {320, 240});
  ASSERT_TRUE(c);
  std::printf("no face: gaze %.0f mm, central windows zncc %.3f, match at %.2f px\n", *gaze,
              c->zncc, c->peak_shift_px);
  EXPECT_LE(std::abs(c->peak_shift_px), 1.0);
  EXPECT_GT(c->zncc, 0.8);
}

}  // namespace
}  // namespace vergence::loop

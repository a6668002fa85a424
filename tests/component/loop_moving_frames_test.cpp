// Frames taken while the horns move (issue 11): measured against the settle model's predicted
// angles when that prediction is certain enough, instead of thrown away. On the ideal head
// following a figure-eight nearly every frame is used and the tracking is no worse; on a head
// whose servos are markedly slower than the configuration says, the prediction is wrong, and
// the loop must still converge on a still face with the same depth and without hunting.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <numeric>

#include "loop_test_support.hpp"
#include "vergence/experiment/fixation.hpp"

namespace vergence::loop {
namespace {

using experiment::FixationResult;
using experiment::fixateOn;
using testing::steppedConfig;

// The true face centre's distance from an eye's image centre, from the ground truth.
double trueOffsetPx(const sim::SimulatedRig& rig, const Config& config, geometry::Eye eye) {
  const rig::SimulationState s = rig.simulationState();
  const auto p = rig.renderer().project(s.physical, eye, s.target_mm);
  if (!p) return 1e9;
  return std::hypot(p->x - config.cameras.width / 2.0, p->y - config.cameras.height / 2.0);
}

struct FollowResult {
  double rms_px = 0;
  double used = 0;          // share of the frames received that were measured
  double moving_share = 0;  // share of the frames received measured while moving
};

// The figure-eight at 600 mm, 100 mm/s, for 20 s after a first convergence on its centre.
FollowResult followFigureEight(const std::string& mode) {
  testing::SimLoop sim(steppedConfig(100, mode));
  EXPECT_TRUE(fixateOn(sim.loop, *sim.rig, {0, 0, 600}).converged);
  sim.rig->setTargetMotion(testing::figureEightAt600());
  const LoopStatus before = sim.loop.status();
  double sum2 = 0;
  const int frames = static_cast<int>(20 * sim.config.cameras.fps);
  for (int i = 0; i < frames; ++i) {
    EXPECT_TRUE(sim.loop.step(1.0));
    for (geometry::Eye eye : {geometry::Eye::Left, geometry::Eye::Right}) {
      const double offset = trueOffsetPx(*sim.rig, sim.config, eye);
      sum2 += offset * offset;
    }
  }
  const LoopStatus after = sim.loop.status();
  const double received = static_cast<double>(after.frames_received - before.frames_received);
  FollowResult r;
  r.rms_px = std::sqrt(sum2 / (2.0 * frames));
  r.used = static_cast<double>(after.frames_processed - before.frames_processed) / received;
  r.moving_share = static_cast<double>(after.frames_moving - before.frames_moving) / received;
  // `frame` counts the frames measured, moving ones included.
  EXPECT_EQ(after.frame - before.frame, after.frames_processed - before.frames_processed);
  // Frames not used are the ones counted as skipped.
  EXPECT_LE(after.frames_skipped_settling - before.frames_skipped_settling,
            after.frames_received - before.frames_received -
                (after.frames_processed - before.frames_processed));
  std::printf("%s figure-eight: RMS %.2f px, frames used %.1f %% (%.1f %% while moving)\n",
              mode.c_str(), r.rms_px, 100 * r.used, 100 * r.moving_share);
  return r;
}

// The bounds are the RMS of the same runs with frames at rest only (before frames taken while
// moving were used): geometric 5.60 px, gradual 34.95 px, fuzzy 5.34 px, of 36.7 %, 36.3 % and
// 39.5 % of the frames. Measured with them: 4.01, 14.24 and 4.85 px, all of the frames.
TEST(LoopMovingFrames, GeometricUsesNineInTenFramesOfAFigureEightAndTracksNoWorse) {
  const FollowResult r = followFigureEight("geometric");
  EXPECT_GE(r.used, 0.9);
  EXPECT_GT(r.moving_share, 0.0);
  EXPECT_LE(r.rms_px, 5.6);
}

TEST(LoopMovingFrames, GradualUsesNineInTenFramesOfAFigureEightAndTracksNoWorse) {
  const FollowResult r = followFigureEight("gradual");
  EXPECT_GE(r.used, 0.9);
  EXPECT_GT(r.moving_share, 0.0);
  EXPECT_LE(r.rms_px, 35.0);
}

TEST(LoopMovingFrames, FuzzyUsesNineInTenFramesOfAFigureEightAndTracksNoWorse) {
  const FollowResult r = followFigureEight("fuzzy");
  EXPECT_GE(r.used, 0.9);
  EXPECT_GT(r.moving_share, 0.0);
  EXPECT_LE(r.rms_px, 5.4);
}

// A stepped head built from `head` (its physical servos) driven by a loop configured with
// `loop_config` (what the server believes about them).
struct ForeignSimLoop {
  ForeignSimLoop(const Config& head, const Config& loop_config)
      : config(loop_config), rig(sim::makeSimulatedRig(head)), loop(config, *rig, nullptr) {}
  Config config;
  std::unique_ptr<sim::SimulatedRig> rig;
  ControlLoop loop;
};

struct StillFaceResult {
  bool converged = false;
  double depth_error_mm = 0;
  std::uint64_t commands = 0;        // to the reading
  std::uint64_t commands_after = 0;  // while the face stays where it is, after the reading
};

std::uint64_t totalMoves(const LoopStatus& s) {
  std::uint64_t n = 0;
  for (const auto& joint : s.servos) n += joint.moves;
  return n;
}

// Fixations on still faces, one after the other, each held for three seconds after its reading.
std::vector<StillFaceResult> fixateStillFaces(const std::string& mode, double servo_slowdown) {
  Config config = steppedConfig(100, mode);
  config.sim.profile = "seed-like";  // deadbands, lens and joint errors: a head not ours
  Config head = config;
  for (Joint joint : kAllJoints) head.servos.joint(joint).servo_speed_deg_s /= servo_slowdown;
  ForeignSimLoop sim(head, config);
  std::vector<StillFaceResult> results;
  for (const cv::Vec3d& target : {cv::Vec3d{0, 0, 600}, cv::Vec3d{90, -40, 420},
                                 cv::Vec3d{-70, 30, 900}, cv::Vec3d{40, 20, 300}}) {
    const LoopStatus before = sim.loop.status();
    const FixationResult f = fixateOn(sim.loop, *sim.rig, target, 600);
    StillFaceResult r;
    r.converged = f.converged && f.depth_mm.has_value();
    if (r.converged) r.depth_error_mm = *f.depth_mm - sim.rig->simulationState().true_depth_mm;
    const LoopStatus read = sim.loop.status();
    r.commands = totalMoves(read) - totalMoves(before);
    for (int i = 0; i < 90; ++i) sim.loop.step(1.0);
    r.commands_after = totalMoves(sim.loop.status()) - totalMoves(read);
    results.push_back(r);
  }
  return results;
}

void slowServosKeepTheStillFaceResults(const std::string& mode, double slowdown) {
  const auto nominal = fixateStillFaces(mode, 1.0);
  const auto slow = fixateStillFaces(mode, slowdown);
  ASSERT_EQ(nominal.size(), slow.size());
  for (std::size_t i = 0; i < slow.size(); ++i) {
    std::printf("%s, servos %.0fx slower, face %zu: depth error %+.2f mm (servos as configured %+.2f mm), commands "
                "%llu (%llu), after the reading %llu (%llu)\n",
                mode.c_str(), slowdown, i, slow[i].depth_error_mm, nominal[i].depth_error_mm,
                static_cast<unsigned long long>(slow[i].commands),
                static_cast<unsigned long long>(nominal[i].commands),
                static_cast<unsigned long long>(slow[i].commands_after),
                static_cast<unsigned long long>(nominal[i].commands_after));
    ASSERT_TRUE(nominal[i].converged) << i;
    EXPECT_TRUE(slow[i].converged) << i;
    // The same depth: the reading is the still frames' on either head (a different last pulse
    // within the deadband moves it by a few tenths of a percent at most).
    EXPECT_LE(std::abs(slow[i].depth_error_mm), std::abs(nominal[i].depth_error_mm) + 3.0) << i;
    // Bounded commands per fixation, and none once there: the head does not hunt.
    EXPECT_LE(slow[i].commands, 2 * nominal[i].commands + 8) << i;
    EXPECT_LE(slow[i].commands_after, 1u) << i;
  }
}

TEST(LoopMovingFrames, GeometricOnServosThreeTimesSlowerThanConfiguredConvergesWithoutHunting) {
  slowServosKeepTheStillFaceResults("geometric", 3.0);
}

TEST(LoopMovingFrames, GradualOnServosThreeTimesSlowerThanConfiguredConvergesWithoutHunting) {
  slowServosKeepTheStillFaceResults("gradual", 3.0);
}

// Slower than even the pose's model error allows for (kSlowestServoFactor): still no hunting.
TEST(LoopMovingFrames, GeometricOnServosSixTimesSlowerThanConfiguredConvergesWithoutHunting) {
  slowServosKeepTheStillFaceResults("geometric", 6.0);
}

}  // namespace
}  // namespace vergence::loop

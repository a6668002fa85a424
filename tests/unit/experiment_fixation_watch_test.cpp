// The experiment's reading of one fixation from the loop's statuses, fed by hand: which frames
// it may read from.
#include <gtest/gtest.h>

#include <deque>

#include "vergence/experiment/fixation.hpp"

namespace vergence::experiment {
namespace {

class ScriptedObserver final : public LoopObserver {
 public:
  std::optional<loop::StatusFrame> next(double) override {
    if (frames.empty()) return std::nullopt;
    loop::StatusFrame f = frames.front();
    frames.pop_front();
    return f;
  }
  loop::LoopStatus latest() const override { return {}; }
  std::deque<loop::StatusFrame> frames;
};

loop::StatusFrame convergedFrame(double exposure_s, double uncertainty_s, double depth_mm, std::uint64_t n) {
  loop::StatusFrame f;
  f.exposure_s = exposure_s;
  f.status.mode = "gradual";
  f.status.converged = true;
  f.status.frame = n;
  f.status.depth_mm = depth_mm;
  f.status.cameras.left.timing_uncertainty_s = f.status.cameras.right.timing_uncertainty_s = uncertainty_s;
  return f;
}

// A gradual-mode watch of the frames after a placement at `placed_s`, read over 4 frames.
FixationResult watchAfter(ScriptedObserver& observer, double placed_s) {
  FixationWatch watch;
  watch.placed_at_s = placed_s;
  watch.mode = "gradual";
  watch.limits.max_frames = 200;
  watch.limits.read_frames = 4;
  return watchFixation(observer, watch, {});
}

// A camera of unknown latency stamps frames on arrival: those that arrive in the first third of
// a second after the placement may still show the old place, where the head had converged.
TEST(FixationWatch, FramesThatMayShowTheOldPlaceAreNotRead) {
  ScriptedObserver observer;
  const double placed = 10.0, period = 1.0 / 30;
  std::uint64_t n = 1;
  for (double t = placed + period; t < placed + 0.35; t += period) {
    observer.frames.push_back(convergedFrame(t, 0.35, 600, n++));  // the old place, as it was
  }
  for (double t = placed + 0.35 + period; t < placed + 2; t += period) {
    observer.frames.push_back(convergedFrame(t, 0.35, 640, n++));
  }
  const FixationResult r = watchAfter(observer, placed);
  ASSERT_TRUE(r.converged) << r.failure;
  ASSERT_TRUE(r.depth_mm);
  EXPECT_DOUBLE_EQ(*r.depth_mm, 640);
  EXPECT_GT(r.time_s, 0.35);
}

TEST(FixationWatch, FramesOfKnownTimingAreReadAsSoonAsTheyAreFresh) {
  ScriptedObserver observer;
  const double placed = 10.0, period = 1.0 / 30;
  std::uint64_t n = 1;
  for (double t = placed + period; t < placed + 1; t += period) {
    observer.frames.push_back(convergedFrame(t, 0.005, 640, n++));
  }
  const FixationResult r = watchAfter(observer, placed);
  ASSERT_TRUE(r.converged) << r.failure;
  EXPECT_LT(r.time_s, 0.2);
}

// Geometric mode reads after its fixation; with the face lost by one eye after it, no depth
// is measured and the status still carries the last one (from the approach): the reading waits
// for the next fixation that keeps the face in both eyes.
TEST(FixationWatch, AFixationThatLosesTheFaceIsNotReadAndTheNextOneIs) {
  ScriptedObserver observer;
  const double placed = 10.0, period = 1.0 / 30;
  std::uint64_t n = 1, fixations = 0, moves = 0;
  const auto frame = [&](bool both, double depth_mm, bool fixate) {
    loop::StatusFrame f = convergedFrame(placed + period * static_cast<double>(n), 0.005, depth_mm, n);
    ++n;
    f.status.mode = "geometric";
    f.status.converged = false;
    f.status.faces[0] = loop::FaceBox{};
    if (both) f.status.faces[1] = loop::FaceBox{};
    if (fixate) {
      ++fixations;
      ++moves;
    }
    f.status.fixations = fixations;
    f.status.servos[2].moves = moves;
    observer.frames.push_back(f);
  };
  frame(true, 527, true);  // the fixation, from the approach's faces
  for (int i = 0; i < 6; ++i) frame(false, 527, false);  // the right eye lost the face
  frame(true, 160, true);  // found again: the next fixation
  for (int i = 0; i < 6; ++i) frame(true, 150, false);
  FixationWatch watch;
  watch.placed_at_s = placed;
  watch.mode = "geometric";
  watch.rule = ReadingRule::AfterFixation;
  watch.limits.max_frames = 200;
  watch.limits.read_frames = 4;
  const FixationResult r = watchFixation(observer, watch, {});
  ASSERT_TRUE(r.converged) << r.failure;
  ASSERT_TRUE(r.depth_mm);
  EXPECT_DOUBLE_EQ(*r.depth_mm, 150);
  EXPECT_EQ(r.fixations, 2u);
}

}  // namespace
}  // namespace vergence::experiment

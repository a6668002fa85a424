// Watching one fixation: stale frames skipped by exposure time, the reading taken by the rule.
#include "vergence/experiment/fixation.hpp"

#include <algorithm>
#include <numeric>

namespace vergence::experiment {

namespace {

std::uint64_t totalMoves(const loop::LoopStatus& s) {
  std::uint64_t total = 0;
  for (const auto& joint : s.servos) total += joint.moves;
  return total;
}

// The earliest this frame may have been exposed: a camera of unknown latency stamps it on
// arrival, a third of a second after the scene it shows, and a reading taken on such frames
// right after the target was placed would describe the place before.
double earliestExposure(const loop::StatusFrame& frame) {
  const auto& c = frame.status.cameras;
  return frame.exposure_s - std::max(c.left.timing_uncertainty_s, c.right.timing_uncertainty_s);
}

void countCommands(FixationResult& result, const loop::LoopStatus& before,
                   const loop::LoopStatus& now) {
  for (int i = 0; i < 4; ++i) result.moves[i] = now.servos[i].moves - before.servos[i].moves;
  result.fixations = now.fixations - before.fixations;
}

void takeReading(FixationResult& result, const loop::StatusFrame& frame, double placed_at_s) {
  const loop::LoopStatus& s = frame.status;
  result.converged = true;
  result.on_target = s.converged;
  result.time_s = frame.exposure_s - placed_at_s;
  result.depth_mm = s.depth_mm;
  result.sigma_mm = s.depth_sigma_mm;
  result.seed_depth_mm = s.seed_depth_mm;
  if (!s.depth_mm) {
    result.converged = false;
    result.failure = "no depth reading at the fixation";
  }
}

}  // namespace

ReadingRule readingRuleFor(const std::string& mode) {
  return mode == "geometric" ? ReadingRule::AfterFixation : ReadingRule::AfterConvergence;
}

const char* readingRuleName(ReadingRule rule) {
  return rule == ReadingRule::AfterFixation ? "after the fixation" : "after convergence";
}

FixationResult watchFixation(LoopObserver& observer, const FixationWatch& watch,
                             std::stop_token stop) {
  FixationResult result;
  loop::LoopStatus last = watch.before;
  std::uint64_t last_moves = totalMoves(watch.before);
  bool fresh_seen = false;
  bool fixation_seen = false;  // the frame that issued the first fixation has gone by
  std::uint64_t fixations_before = watch.before.fixations;  // the fixation awaited is a later one
  int run = 0;                 // settled frames counted towards the reading
  int silent = 0;
  for (int frame = 1; frame <= watch.limits.max_frames; ++frame) {
    if (stop.stop_requested()) {
      result.failure = "stopped";
      result.aborted = true;
      break;
    }
    const auto observed = observer.next(watch.limits.frame_timeout_s);
    if (!observed) {
      --frame;  // no frame came: not one of the budget
      if (++silent >= watch.limits.max_silent_waits) {
        result.failure = "no frames from the cameras";
        result.aborted = true;
        break;
      }
      continue;
    }
    silent = 0;
    const loop::LoopStatus& s = observed->status;
    last = s;
    const std::uint64_t moves = totalMoves(s);
    const bool commanded = moves != last_moves;  // this cycle sent a command
    last_moves = moves;
    if (s.mode != watch.mode) {
      result.failure = "the mode changed to " + s.mode + " during the experiment";
      result.aborted = true;
      break;
    }
    // Perhaps exposed before the target stood there: it may show the old scene.
    if (earliestExposure(*observed) < watch.placed_at_s) continue;
    if (s.settling) continue;  // not measured: the horns were still moving
    if (!fresh_seen) {
      fresh_seen = true;
      if (watch.on_first_fresh_frame) watch.on_first_fresh_frame();
    }
    if (watch.rule == ReadingRule::AfterFixation && !fixation_seen &&
        s.fixations > fixations_before) {
      // This cycle issued the fixation; the reading comes from the frames after it.
      fixation_seen = true;
      run = 0;
      continue;
    }
    if (watch.rule == ReadingRule::AfterFixation && fixation_seen) {
      // Read as the seed did, after the one fixation, whether or not it reached the target;
      // averaged over the settled frames until the next command.
      if (!(s.faces[0] && s.faces[1])) {
        // No depth is measured without the face in both eyes: the status still shows the
        // last one, from before the fixation. (At 15 cm on a 250 mm baseline each eye sees
        // the face 40 degrees from the side, and the detector can lose it after the move: the
        // protocol read 52.7 cm there, the approach's depth.) The reading waits for the next
        // fixation that keeps the face in view.
        fixation_seen = false;
        fixations_before = s.fixations;
        run = 0;
        continue;
      }
      if (commanded || ++run > watch.limits.read_frames) {
        result.frames = frame;
        takeReading(result, *observed, watch.placed_at_s);
        break;
      }
      continue;
    }
    // Convergence (or, before any fixation, already on target): a run of converged frames.
    run = s.converged && !commanded ? run + 1 : 0;
    if (run > watch.limits.read_frames) {
      result.frames = frame;
      takeReading(result, *observed, watch.placed_at_s);
      break;
    }
  }
  if (!result.converged && result.failure.empty()) {
    result.failure = "no reading within " + std::to_string(watch.limits.max_frames) + " frames";
  }
  countCommands(result, watch.before, last);
  return result;
}

FixationResult fixateOn(loop::ControlLoop& loop, rig::SimulationControl& simulation,
                        const cv::Vec3d& target_mm, int max_frames, int read_frames) {
  SteppedObserver observer(loop);
  FixationWatch watch;
  watch.before = loop.status();
  simulation.placeTarget(target_mm);
  watch.placed_at_s = simulation.simulationState().time_s;
  watch.rule = ReadingRule::AfterConvergence;
  watch.mode = watch.before.mode;
  watch.limits.max_frames = max_frames;
  watch.limits.read_frames = read_frames;
  return watchFixation(observer, watch, {});
}

}  // namespace vergence::experiment

// One fixation as the seed measured it: the target has just been placed; watch the loop's
// cycles until the mode's reading is due and take it, with the commands each joint got and
// the time it took. Geometric mode reads after its fixation (the seed's "single data packet"),
// every other mode after convergence.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <opencv2/core.hpp>
#include <optional>
#include <stop_token>
#include <string>

#include "vergence/experiment/loop_observer.hpp"
#include "vergence/loop/loop_status.hpp"
#include "vergence/rig/simulation_control.hpp"

namespace vergence::experiment {

enum class ReadingRule {
  AfterFixation,     // the first settled frames after the first fixation command (or on target)
  AfterConvergence,  // settled frames with both eyes on target
};
ReadingRule readingRuleFor(const std::string& mode);
const char* readingRuleName(ReadingRule rule);

struct FixationLimits {
  int max_frames = 600;          // frames after the placement before giving up (20 s at 30 fps)
  int read_frames = 4;           // further settled frames averaged into the reading
  double frame_timeout_s = 1.0;  // one wait for a frame
  int max_silent_waits = kMaxSilentWaits;  // that many waits without a frame: cameras down
};

struct FixationResult {
  bool converged = false;  // the reading was taken as the rule says
  bool on_target = false;  // both eyes within the tolerance at the reading
  int frames = 0;          // stereo frames from the placement to the reading
  double time_s = 0;       // rig clock from the placement to the reading's exposure
  std::optional<double> depth_mm;
  std::optional<double> sigma_mm;
  std::optional<double> seed_depth_mm;   // the seed's Algorithm 4 from the servo angles
  std::array<std::uint64_t, 4> moves{};  // commands per joint (pan, tilt, left, right)
  std::uint64_t fixations = 0;           // geometric fixation commands
  std::string failure;                   // why there is no reading
  bool aborted = false;  // stopped, the mode switched, or no frames: the experiment cannot go on
};

struct FixationWatch {
  loop::LoopStatus before;  // the newest status before the placement
  double placed_at_s = 0;   // rig clock once the target stood there
  ReadingRule rule = ReadingRule::AfterConvergence;
  std::string mode;  // frames from another mode end the watch (someone switched)
  FixationLimits limits;
  // Called once on the first settled frame exposed after the placement (a geometric mode
  // that fixates only on request gets its request here, not from a stale frame).
  std::function<void()> on_first_fresh_frame;
};

FixationResult watchFixation(LoopObserver& observer, const FixationWatch& watch,
                             std::stop_token stop);

// Test and tool convenience on a stepped loop: places the simulated target, then waits for
// convergence (and `read_frames` more converged frames, whose mean is the reading).
FixationResult fixateOn(loop::ControlLoop& loop, rig::SimulationControl& simulation,
                        const cv::Vec3d& target_mm, int max_frames = 300, int read_frames = 4);

}  // namespace vergence::experiment

// Whether the servo controller really sends the pulses the loop commanded. A Maestro clamps
// every target to the channel limits stored in its own settings, silently; with stored limits
// narrower than the configuration the head is not where the loop believes. So the pulses are
// read back (Get Position) as a move arrives: asked for a frame before the settle model's
// arrival, judged at arrival, and the loop holds its next command until the answer is in (a
// controller that moved on would make every answer stale). A difference that is the same on a
// second read a frame later is a limit: the joint, its channel and the limit are recorded, and
// the loop adopts the real pulses for its angles, its depth and its next command. A read-back
// the watchdog made (the head held while the loop stalled) is adopted at once. A device that
// does not answer is not waited for beyond a few frames. Runs on the loop thread.
#pragma once

#include <optional>
#include <vector>

#include "vergence/config/config.hpp"
#include "vergence/loop/loop_status.hpp"
#include "vergence/rig/servo_controller.hpp"

namespace vergence::loop {

class PulseReadback {
 public:
  // Reads that keep differing from each other (the pulses never come to rest: the configured
  // speed limits are slower than the real ones, say) are given up on after this many.
  static constexpr int kMaxReads = 8;
  // Frames to wait for an answer before going on without one.
  static constexpr int kMaxWaitFrames = 5;

  struct Adoption {
    rig::JointPositions positions{};  // the targets the loop should take as its own
    bool held = false;                // the watchdog's hold, not a stored limit
  };

  explicit PulseReadback(const ServosConfig& servos);

  // Once per frame, with the targets the loop believes in, whether they have arrived at this
  // frame's exposure, and whether they will have by the next one.
  std::optional<Adoption> update(rig::ServoController& servos, const rig::JointPositions& targets,
                                 bool settled, bool settled_by_next_frame);
  // The move has arrived but its pulses are not confirmed yet: do not control from this frame.
  bool confirming() const { return confirming_; }
  // The stored limits found so far narrow the loop's own copy of the joint limits, so the
  // planner stops asking for what the Maestro will not do (and flags the joint at_limit).
  void narrow(ServosConfig& servos) const;
  const std::vector<StoredLimit>& limits() const { return limits_; }
  // Forget the read in progress (the loop starts again); the limits found stay.
  void restart();

 private:
  void judge(const rig::JointPositions& targets, const rig::JointPositions& pulses,
             std::optional<Adoption>& adopt);
  void recordLimits(const rig::JointPositions& targets, const rig::JointPositions& pulses);
  static bool matches(const rig::JointPositions& targets, const rig::JointPositions& pulses);
  static Adoption adoption(const rig::JointPositions& targets, const rig::JointPositions& pulses,
                           bool held);

  ServosConfig servos_;  // as configured, for the report
  rig::JointPositions for_{};
  bool requested_ = false;
  bool retry_ = false;  // ask again on the next frame (a second read must be a frame later)
  bool done_ = false;
  bool confirming_ = false;
  bool answering_ = true;  // false after a wait ran out: no more waiting until an answer comes
  int waited_ = 0;
  int reads_ = 0;
  std::optional<rig::JointPositions> previous_;  // the last read that did not match
  std::vector<StoredLimit> limits_;
};

}  // namespace vergence::loop

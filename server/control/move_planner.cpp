// Clamping and deadband handling between a controller's angles and the servo targets.
#include "vergence/control/move_planner.hpp"

#include <cmath>
#include <cstdlib>

#include "vergence/control/joint_angles.hpp"
#include "vergence/geometry/joint_mapping.hpp"

namespace vergence::control {

namespace {

// A real servo's deadband may be larger than the configuration says (the HXT900's datasheet
// says 4 us, 16 qus; others say 5 or 8 us): a via below takes one and a half times the
// configured width, so that the return from it still moves the horn on a head whose deadband
// is up to that. (A return of the deadband plus one on a head with a larger one does not move
// the horn at all: the eye rests on the wrong side of its pulse, and seed-like seed 1 with
// such horns read 150 cm 1.5 % long after calibration; with this margin 0.2 % short.)
int viaStep(const JointConfig& joint) {
  return static_cast<int>(std::ceil(1.5 * joint.deadband_qus)) + 1;
}

// The overshoot target: past the wanted one in the direction of travel, or (at a limit) the
// other way, so that the move there and the move back both exceed the deadband.
int overshootTarget(const JointConfig& joint, int current, int wanted) {
  const int step = static_cast<int>(std::ceil(joint.deadband_qus)) + 1;
  const int direction = wanted >= current ? 1 : -1;
  const int past = wanted + direction * step;
  if (past >= joint.min_qus && past <= joint.max_qus) return past;
  return geometry::clampPosition(joint, current - direction * step);
}

// Where an eye goes first so that it arrives at `wanted` from below, or nullopt when it may go
// straight there (it comes from below anyway, with the horn already lagging on that side).
std::optional<int> belowTarget(const JointConfig& joint, int current, int wanted, int approach) {
  if (joint.deadband_qus <= 0) return std::nullopt;
  const int step = viaStep(joint);
  const int rise = wanted - current;
  if (rise >= step || (rise > 0 && approach > 0)) return std::nullopt;
  const int via = wanted - step;
  if (via < joint.min_qus) return std::nullopt;  // at the bottom limit: from above it must be
  return via;
}

}  // namespace

bool approachesFromBelow(Joint joint) { return joint == Joint::Left || joint == Joint::Right; }

MovePlan planMove(const ControlContext& context, const rig::JointPositions& current,
                  const ControlCommand& command, const Approach& approach) {
  MovePlan plan;
  plan.approach = approach;
  plan.now = current;
  rig::JointPositions final_targets = current;
  bool needs_return = false;
  for (Joint joint : kAllJoints) {
    const int i = static_cast<int>(joint);
    const JointConfig& config = context.servos.joint(joint);
    if (!std::isfinite(jointAngle(command.angles, joint))) continue;  // a degenerate solution: hold
    bool limited = false;
    const int wanted = context.clampedPositionOf(joint, jointAngle(command.angles, joint), &limited);
    plan.at_limit[i] = limited;
    const int delta = std::abs(wanted - current[i]);
    if (delta == 0) continue;
    // A horn at rest lags its pulse by half the deadband on the side it came from. Onward, any
    // change moves it by as much; back the other way, the first deadband's worth of change
    // only crosses that lag (a 16 qus step back on a 16 qus deadband moves nothing): such a
    // reversal is swallowed, and a decisive one overshoots and returns, arriving from the
    // side it came from. A small step onward goes straight: overshooting it would turn the
    // horn round and land it on the other side of its pulse, moving it the step plus the
    // whole deadband (a tilt 15 qus apart then hunted 31 qus to and fro, 1.6 s a round).
    const int travel = wanted > current[i] ? 1 : -1;
    const bool swallowed = approach[i] != travel && delta <= config.deadband_qus;
    const bool small = delta < config.deadband_qus;
    plan.below_deadband[i] = small || swallowed;
    if ((small || swallowed) && command.policy[i] == MovePolicy::HoldIfSmall) continue;
    plan.moved[i] = true;
    final_targets[i] = wanted;
    if (approachesFromBelow(joint)) {
      const std::optional<int> via = belowTarget(config, current[i], wanted, approach[i]);
      plan.now[i] = via.value_or(wanted);
      plan.approach[i] = via || wanted > current[i] ? 1 : -1;
      plan.below_deadband[i] = plan.below_deadband[i] && !via;
      needs_return = needs_return || via.has_value();
    } else if (swallowed && command.policy[i] == MovePolicy::Decisive) {
      plan.now[i] = overshootTarget(config, current[i], wanted);
      plan.approach[i] = wanted > plan.now[i] ? 1 : -1;  // the return's direction
      plan.below_deadband[i] = false;  // both moves are decisive
      needs_return = true;
    } else {
      plan.now[i] = wanted;
      plan.approach[i] = travel;
      if (command.policy[i] == MovePolicy::Decisive) plan.below_deadband[i] = false;
    }
  }
  if (needs_return) plan.then = final_targets;
  return plan;
}

rig::JointPositions neutralPositions(const ServosConfig& servos) {
  rig::JointPositions p{};
  for (Joint j : kAllJoints) p[static_cast<int>(j)] = servos.joint(j).neutral_qus;
  return p;
}

}  // namespace vergence::control

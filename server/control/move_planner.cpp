// Clamping and deadband handling between a controller's angles and the servo targets.
#include "vergence/control/move_planner.hpp"

#include <cmath>
#include <cstdlib>

#include "vergence/geometry/joint_mapping.hpp"

namespace vergence::control {

namespace {

double angleOf(const geometry::HeadAngles& a, Joint joint) {
  switch (joint) {
    case Joint::Pan: return a.pan_deg;
    case Joint::Tilt: return a.tilt_deg;
    case Joint::Left: return a.left_deg;
    case Joint::Right: return a.right_deg;
  }
  return 0;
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

}  // namespace

MovePlan planMove(const ServosConfig& servos, const rig::JointPositions& current,
                  const ControlCommand& command) {
  MovePlan plan;
  plan.now = current;
  rig::JointPositions final_targets = current;
  bool needs_return = false;
  for (Joint joint : kAllJoints) {
    const int i = static_cast<int>(joint);
    const JointConfig& config = servos.joint(joint);
    if (!std::isfinite(angleOf(command.angles, joint))) continue;  // a degenerate solution: hold
    bool limited = false;
    const int wanted =
        geometry::angleToClampedPosition(config, angleOf(command.angles, joint), &limited);
    plan.at_limit[i] = limited;
    const int delta = std::abs(wanted - current[i]);
    if (delta == 0) continue;
    const bool small = delta < config.deadband_qus;
    plan.below_deadband[i] = small;
    if (small && command.policy[i] == MovePolicy::HoldIfSmall) continue;
    plan.moved[i] = true;
    final_targets[i] = wanted;
    if (small && command.policy[i] == MovePolicy::Decisive) {
      plan.now[i] = overshootTarget(config, current[i], wanted);
      plan.below_deadband[i] = false;  // both moves are decisive
      needs_return = true;
    } else {
      plan.now[i] = wanted;
    }
  }
  if (needs_return) plan.then = final_targets;
  return plan;
}

geometry::HeadAngles anglesOf(const ServosConfig& servos, const rig::JointPositions& p) {
  const auto angle = [&](Joint j) {
    return geometry::positionToAngle(servos.joint(j), p[static_cast<int>(j)]);
  };
  return {angle(Joint::Pan), angle(Joint::Tilt), angle(Joint::Left), angle(Joint::Right)};
}

rig::JointPositions neutralPositions(const ServosConfig& servos) {
  rig::JointPositions p{};
  for (Joint j : kAllJoints) p[static_cast<int>(j)] = servos.joint(j).neutral_qus;
  return p;
}

}  // namespace vergence::control

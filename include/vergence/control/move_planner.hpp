// From wanted joint angles to servo targets: rounded once, clamped to the limits (flagged),
// and the deadband respected: a correction the horn would swallow is either held back, sent
// as is, or made decisive by overshooting and returning, each move larger than the deadband.
#pragma once

#include <array>
#include <optional>

#include "vergence/config/config.hpp"
#include "vergence/control/controller.hpp"
#include "vergence/rig/servo_controller.hpp"

namespace vergence::control {

struct MovePlan {
  rig::JointPositions now{};                 // send at once
  std::optional<rig::JointPositions> then;   // send once `now` has settled (the return)
  std::array<bool, 4> at_limit{};
  std::array<bool, 4> below_deadband{};      // a correction smaller than the deadband was wanted
  std::array<bool, 4> moved{};               // the joint's target changes
  bool empty() const { return moved == std::array<bool, 4>{}; }
};

MovePlan planMove(const ServosConfig& servos, const rig::JointPositions& current,
                  const ControlCommand& command);

// The head's angles for servo targets (contract mapping).
geometry::HeadAngles anglesOf(const ServosConfig& servos, const rig::JointPositions& positions);
rig::JointPositions neutralPositions(const ServosConfig& servos);

}  // namespace vergence::control

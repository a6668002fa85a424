// From wanted joint angles to servo targets: rounded once, clamped to the limits (flagged),
// and the deadband respected: a correction the horn would swallow is either held back, sent
// as is, or made decisive by overshooting and returning, each move larger than the deadband.
//
// The eyes always arrive from the same side. A servo with a deadband comes to rest up to half
// of it short of its pulse, on the side it came from: 8 qus (0.18 deg) either way on an HXT900,
// which at 1.5 m and a 100 mm baseline is 14 cm of depth. Arriving from below every time
// turns that into one constant offset, which calibration learns; a move down (or the first
// move, when the side is unknown) goes below the target by more than the deadband first.
#pragma once

#include <array>
#include <optional>

#include "vergence/config/config.hpp"
#include "vergence/control/control_context.hpp"
#include "vergence/control/controller.hpp"
#include "vergence/rig/servo_controller.hpp"

namespace vergence::control {

// The side each joint's horn last arrived from: +1 from below (lower positions), -1 from
// above, 0 not known (power-up). Only the eyes are kept to one side (the neck's rest errors
// do not change the vergence); the neck's side tells which of its moves its deadband swallows.
using Approach = std::array<int, 4>;

struct MovePlan {
  rig::JointPositions now{};                 // send at once
  std::optional<rig::JointPositions> then;   // send once `now` has settled (the return)
  std::array<bool, 4> at_limit{};
  std::array<bool, 4> below_deadband{};      // a correction smaller than the deadband was wanted
  std::array<bool, 4> moved{};               // the joint's target changes
  Approach approach{};                       // the sides the horns arrive from after the plan
  bool empty() const { return moved == std::array<bool, 4>{}; }
};

// `command.angles` are physical; the context's calibration maps them to positions.
MovePlan planMove(const ControlContext& context, const rig::JointPositions& current,
                  const ControlCommand& command, const Approach& approach = {});
// The eyes: the joints kept to one side of approach.
bool approachesFromBelow(Joint joint);

rig::JointPositions neutralPositions(const ServosConfig& servos);

}  // namespace vergence::control

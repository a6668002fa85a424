// What the head does when the server stops (servos.on_exit), for any servo controller:
// off = pulses off (the seed), neutral = to neutral, wait for arrival, then off, hold = nothing.
#pragma once

#include "vergence/config/config.hpp"
#include "vergence/rig/clock.hpp"
#include "vergence/rig/servo_controller.hpp"

namespace vergence::rig {

void applyOnExit(ServoController& servos, const ServosConfig& config, const Clock& clock);

}  // namespace vergence::rig

// What the head does when the server stops or the loop fails (servos.on_exit), for any servo
// device: off = pulses off (the seed), neutral = to neutral, wait for arrival, then off,
// hold = nothing.
#pragma once

#include "vergence/config/config.hpp"
#include "vergence/rig/clock.hpp"
#include "vergence/rig/servo_controller.hpp"
#include "vergence/rig/servo_device.hpp"

namespace vergence::rig {

// On the device itself, on the caller's thread (blocks for the neutral wait, at most 3 s).
void applyOnExit(ServoDevice& servos, const ServosConfig& config, const Clock& clock);
// Through the writer: it stands aside while the sequence runs (ServoController::withDevice).
void applyOnExit(ServoController& servos, const ServosConfig& config, const Clock& clock);

}  // namespace vergence::rig

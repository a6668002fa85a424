// The byte stream the real and the simulated controllers both send for a set of joint targets:
// each target clamped to its joint's limits (0 = off passes), then one Set Target per joint on
// the Micro Maestro, Set Multiple Targets for runs of contiguous channels on the Mini models.
#pragma once

#include "vergence/config/config.hpp"
#include "vergence/maestro/protocol.hpp"
#include "vergence/rig/servo_controller.hpp"

namespace vergence::maestro {

Framing framingOf(const ServosConfig& config);
// Into [min_qus, max_qus]; 0 stays 0 (pulses off). Never a pulse outside the joint's limits.
int clampTarget(const JointConfig& joint, int target_qus);
rig::JointPositions clampTargets(const ServosConfig& config, const rig::JointPositions& targets);
// The targets (already clamped) as commands for the configured model.
Bytes encodeTargets(const ServosConfig& config, const rig::JointPositions& clamped);
// Set Speed and Set Acceleration for every joint, sent when the device is opened.
Bytes encodeLimits(const ServosConfig& config);

}  // namespace vergence::maestro

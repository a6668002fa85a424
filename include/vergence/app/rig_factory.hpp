// Makes the rig the configuration describes: simulated cameras and servos, real cameras and a
// real Maestro, or real cameras with simulated servos (a dry run). The only place that asks.
#pragma once

#include <memory>

#include "vergence/config/config.hpp"
#include "vergence/rig/rig.hpp"

namespace vergence::app {

// Throws std::runtime_error naming the part that could not be made.
std::unique_ptr<rig::Rig> makeRig(const Config& config);

}  // namespace vergence::app

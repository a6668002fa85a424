// Makes the rig the configuration describes: simulated cameras and servos, real cameras and a
// real Maestro, or real cameras with simulated servos (a dry run). The only place that asks.
#pragma once

#include <memory>

#include "vergence/config/config.hpp"
#include "vergence/rig/rig.hpp"

namespace vergence::app {

// Throws std::runtime_error naming the part that could not be made.
std::unique_ptr<rig::Rig> makeRig(const Config& config);

// What can be checked about the sources without opening a device: a camera this build has no
// reader for (one that needs videoio in a build without it) is refused, a replayed recording
// is opened and read through. Throws ConfigError naming the key (--check-config and start).
void checkSources(const Config& config);

}  // namespace vergence::app

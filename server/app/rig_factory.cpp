// The one place that turns the configuration into a simulated or a hardware rig.
#include "vergence/app/rig_factory.hpp"

#include <stdexcept>

#include "vergence/app/hardware_rig.hpp"
#include "vergence/app/replay_rig.hpp"
#include "vergence/config/config_loader.hpp"
#include "vergence/rig/videoio_support.hpp"
#include "vergence/sim/simulated_rig.hpp"

namespace vergence::app {

std::unique_ptr<rig::Rig> makeRig(const Config& config) {
  // Simulated cameras render from the simulated servos, so they come as one rig; the loader
  // has already refused simulated cameras with a real Maestro.
  if (config.simulatedCameras()) return sim::makeSimulatedRig(config);
  // A recording plays the cameras; the loader has already refused it with a real Maestro.
  if (config.replayedCameras()) return std::make_unique<ReplayRig>(config);
  return std::make_unique<HardwareRig>(config);
}

void checkSources(const Config& config) {
  for (const auto& [key, source] : {std::pair{"cameras.left", &config.cameras.left},
                                    std::pair{"cameras.right", &config.cameras.right}}) {
    if (const auto refusal = rig::videoioRefusal(key, *source, rig::videoioBuilt()))
      throw ConfigError(*refusal);
  }
  openReplayedRecording(config);
}

}  // namespace vergence::app

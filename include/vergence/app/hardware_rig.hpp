// Real cameras with a real Maestro, or with simulated servos as a dry run (commands go to a
// simulated Maestro and nowhere else; the servo status says dry_run).
#pragma once

#include <memory>

#include "vergence/config/config.hpp"
#include "vergence/rig/clock.hpp"
#include "vergence/rig/rig.hpp"

namespace vergence::app {

class HardwareRig final : public rig::Rig {
 public:
  explicit HardwareRig(const Config& config);
  ~HardwareRig() override;

  rig::Clock& clock() override { return clock_; }
  rig::StereoCamera& cameras() override { return *cameras_; }
  rig::ServoController& servos() override { return *servos_; }

 private:
  rig::SteadyClock clock_;
  std::unique_ptr<rig::ServoController> servos_;
  std::unique_ptr<rig::StereoCamera> cameras_;
};

}  // namespace vergence::app

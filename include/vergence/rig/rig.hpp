// A whole rig: its clock, camera pair and servo controller, real or simulated, made from the
// configuration. Nothing that uses a Rig asks which kind it is (simulation() aside, for /api/sim).
#pragma once

#include <memory>
#include <optional>

#include "vergence/config/config.hpp"
#include "vergence/rig/clock.hpp"
#include "vergence/rig/servo_controller.hpp"
#include "vergence/rig/simulation_control.hpp"
#include "vergence/rig/stereo_camera.hpp"

namespace vergence::rig {

class Rig {
 public:
  virtual ~Rig() = default;
  virtual Clock& clock() = 0;
  virtual StereoCamera& cameras() = 0;
  virtual ServoController& servos() = 0;
  // Non-null only for a simulated rig.
  virtual SimulationControl* simulation() { return nullptr; }
  // Where the head is when the loop starts, when the rig knows it (a replayed recording);
  // nullopt: at neutral.
  virtual std::optional<JointPositions> initialPositions() const { return std::nullopt; }
};

}  // namespace vergence::rig

// One servo controller's hardware: a Pololu Maestro on a tty, or the simulated one fed the
// same bytes. Every call may block on the device (for up to its read timeout), so only one
// thread uses it: the servo writer (rig::ServoWriter), or a stop sequence while the writer
// stands aside (ServoController::withDevice).
#pragma once

#include <cstdint>
#include <optional>

#include "vergence/config/config.hpp"
#include "vergence/rig/servo_controller.hpp"

namespace vergence::rig {

class ServoDevice {
 public:
  virtual ~ServoDevice() = default;
  // Sends the targets; each is clamped to its joint's configured limits before encoding,
  // whatever the caller asked. Returns false when the device is not there (it keeps trying:
  // a device that vanished is reopened with backoff on later calls).
  virtual bool setTargets(const JointPositions& targets_qus) = 0;
  // Pulses off on every joint (the seed's shutdown).
  virtual bool relax() = 0;
  // The pulse the controller is sending now (Get Position), not where the horn is.
  virtual std::optional<int> position(Joint joint) = 0;
  // Get Moving State; unreliable on the Micro Maestro, never relied upon alone.
  virtual std::optional<bool> moving() = 0;
  // Get Errors; the bits also land in status() (error_bits, errors, errors_description).
  virtual std::optional<std::uint16_t> readErrors() = 0;
  // The targets last sent, after clamping.
  virtual JointPositions lastTargets() const = 0;
  virtual ServoControllerStatus status() const = 0;
};

}  // namespace vergence::rig

// The four joints' servos as the loop sees them: a Maestro on a tty, or the simulated one.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "vergence/config/config.hpp"

namespace vergence::rig {

// Positions in quarter-microseconds per joint, indexed by Joint; 0 means pulses off.
using JointPositions = std::array<int, 4>;

struct ServoControllerStatus {
  std::string device;        // "sim" or the tty path
  bool connected = false;
  bool dry_run = false;      // commands go nowhere (real cameras, simulated servos)
  std::string error;         // the last failure, named
  std::uint64_t commands_sent = 0;
  std::uint16_t error_bits = 0;  // last Get Errors reply
  std::uint64_t reconnects = 0;
};

class ServoController {
 public:
  virtual ~ServoController() = default;
  // Sends the targets; each is clamped to its joint's configured limits before encoding,
  // whatever the caller asked. Returns false when the device is not there (it keeps trying).
  virtual bool setTargets(const JointPositions& targets_qus) = 0;
  // Pulses off on every joint (the seed's shutdown).
  virtual bool relax() = 0;
  // The pulse the controller is sending now (Get Position), not where the horn is.
  virtual std::optional<int> position(Joint joint) = 0;
  // Get Moving State; unreliable on the Micro Maestro, never relied upon alone.
  virtual std::optional<bool> moving() = 0;
  // The targets last sent (what the loop commanded), after clamping.
  virtual JointPositions lastTargets() const = 0;
  virtual ServoControllerStatus status() const = 0;
};

}  // namespace vergence::rig

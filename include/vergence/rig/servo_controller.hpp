// The four joints' servos as the loop sees them: it hands over targets and never waits on the
// device. One implementation (rig::ServoWriter) puts any ServoDevice (a Maestro on a tty, the
// simulated one) behind a writer thread; the loop cannot tell which device it drives.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "vergence/config/config.hpp"

namespace vergence::rig {

// Positions in quarter-microseconds per joint, indexed by Joint; 0 means pulses off.
using JointPositions = std::array<int, 4>;

struct ServoControllerStatus {
  std::string device;        // "sim" or the tty path
  bool connected = false;
  bool dry_run = false;      // commands go nowhere (real cameras, simulated servos)
  std::string error;         // the last I/O failure, named; empty when the device answers
  std::uint64_t commands_sent = 0;
  std::uint64_t reconnects = 0;

  // Get Errors, polled about once a second (reading them clears them on the device).
  std::uint16_t error_bits = 0;        // the newest reply
  std::vector<std::string> errors;     // its bits named: "serial_protocol", ...
  std::string errors_description;      // "the Maestro reports: serial_protocol"; empty for 0
  std::uint16_t errors_seen_bits = 0;  // every bit any reply has had since the start
  std::uint64_t error_polls = 0;

  // The writer (filled by ServoWriter, not by a device).
  std::uint64_t targets_handed = 0;     // setTargets calls
  std::uint64_t targets_coalesced = 0;  // replaced by newer ones before they were written
  std::uint64_t readbacks = 0;          // Get Position read-backs of every joint
  std::uint64_t writer_failures = 0;    // exceptions caught at the top of the writer thread
  std::string writer_last_failure;

  // The watchdog: the loop silent longer than the limit stops the head.
  double watchdog_limit_s = 0;   // 0: no watchdog (a stepped simulation, where time stops too)
  bool watchdog_tripped = false;
  std::uint64_t watchdog_trips = 0;
  double loop_silent_s = 0;      // since the loop last showed it was alive (rig clock)
};

// The pulses the device really sends, read back (Get Position on every joint) after the
// targets `for_targets` had been written: a joint where they differ was clamped by the
// device's own limits, or stopped by the watchdog (`held`).
struct PositionReadback {
  JointPositions for_targets{};
  JointPositions positions{};
  bool held = false;
  double time_s = 0;  // rig clock
};

class ServoDevice;

class ServoController {
 public:
  virtual ~ServoController() = default;
  // Clamps each target to its joint's configured limits, hands them to the writer and returns
  // at once; the newest targets win (older ones not yet written are dropped). Feeds the
  // watchdog (once loopAlive has armed it). False while the device is known to be away.
  virtual bool setTargets(const JointPositions& targets_qus) = 0;
  // The targets last handed over, after clamping: what the head is commanded to do.
  virtual JointPositions lastTargets() const = 0;
  // Asks for a PositionReadback once the current targets are written; it comes back through
  // takeReadback() on a later call.
  virtual void requestReadback() = 0;
  virtual std::optional<PositionReadback> takeReadback() = 0;
  // The loop completed a cycle (feeds the watchdog, and arms it the first time).
  virtual void loopAlive() = 0;
  // The loop stopped on purpose (a stop, or a failure it handles): no watchdog until it is
  // alive again.
  virtual void loopStopped() = 0;
  virtual ServoControllerStatus status() const = 0;
  // Runs `action` on the device with the writer out of the way, on the caller's thread, and
  // drops any target not written yet (it is superseded): the stop sequences. Blocks for as
  // long as the action and the device take; never called from the loop's normal path.
  virtual void withDevice(const std::function<void(ServoDevice&)>& action) = 0;
};

}  // namespace vergence::rig

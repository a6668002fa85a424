// The real head's servo controller: a Pololu Maestro on a tty. Targets are clamped to the
// joints' limits before encoding; when the device vanishes (USB unplugged) it says so in
// status() and reopens it with backoff on later calls, then re-sends limits and targets.
// A blocking device: the servo writer thread (rig::ServoWriter) is what calls it.
#pragma once

#include <memory>
#include <mutex>
#include <optional>

#include "vergence/config/config.hpp"
#include "vergence/maestro/protocol.hpp"
#include "vergence/maestro/serial_error.hpp"
#include "vergence/maestro/serial_port.hpp"
#include "vergence/rig/clock.hpp"
#include "vergence/rig/servo_device.hpp"

namespace vergence::maestro {

struct ReconnectPolicy {
  double initial_backoff_s = 0.5;  // first retry this long after a failure
  double max_backoff_s = 5.0;      // doubling up to this
};

class MaestroServoController final : public rig::ServoDevice {
 public:
  // Tries to open config.device at once; if that fails the controller still exists, says why
  // in status(), and retries on later calls (no thread: each call checks the backoff).
  MaestroServoController(const ServosConfig& config, const rig::Clock& clock,
                         ReconnectPolicy policy = {});

  bool setTargets(const rig::JointPositions& targets_qus) override;
  bool relax() override;
  std::optional<int> position(Joint joint) override;
  std::optional<bool> moving() override;
  rig::JointPositions lastTargets() const override;
  rig::ServoControllerStatus status() const override;

  std::optional<std::uint16_t> readErrors() override;
  // What servos.on_exit asks for at shutdown, called by the owner: off = pulses off;
  // neutral = neutral, wait (bounded) for the pulses and then the horns to arrive, then off;
  // hold = leave the pulses on where they are.
  void applyOnExit();

 private:
  bool ensureOpenLocked();
  bool sendLocked(const Bytes& bytes);
  std::optional<Bytes> queryLocked(const Bytes& bytes, std::size_t reply_size);
  void failedLocked(const SerialError& error);
  void setError(const std::string& error, bool connected);

  ServosConfig config_;
  Framing framing_;
  const rig::Clock& clock_;
  ReconnectPolicy policy_;

  std::mutex io_mutex_;  // the port, one command and its reply at a time
  std::unique_ptr<SerialPort> port_;
  double next_attempt_s_ = 0;
  double backoff_s_;
  bool ever_connected_ = false;
  bool targets_sent_ = false;

  mutable std::mutex state_mutex_;  // status and targets, readable while a command is out
  rig::JointPositions last_targets_{};
  rig::ServoControllerStatus status_;
};

}  // namespace vergence::maestro

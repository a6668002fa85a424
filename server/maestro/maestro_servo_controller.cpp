// MaestroServoController: commands through the shared encoder onto a SerialPort, replies
// decoded as two full bytes, failures classified into "vanished, reopen later" and the rest.
#include "vergence/maestro/maestro_servo_controller.hpp"

#include <algorithm>
#include <cmath>

#include "vergence/maestro/error_bits.hpp"
#include "vergence/maestro/target_encoding.hpp"
#include "vergence/rig/on_exit.hpp"

namespace vergence::maestro {

MaestroServoController::MaestroServoController(const ServosConfig& config, const rig::Clock& clock,
                                               ReconnectPolicy policy)
    : config_(config),
      framing_(framingOf(config)),
      clock_(clock),
      policy_(policy),
      backoff_s_(policy.initial_backoff_s) {
  status_.device = config.device;
  std::lock_guard lock(io_mutex_);
  next_attempt_s_ = clock_.now();
  ensureOpenLocked();
}

void MaestroServoController::setError(const std::string& error, bool connected) {
  std::lock_guard lock(state_mutex_);
  status_.error = error;
  status_.connected = connected;
}

// Opens the port if it is closed and the backoff allows; on success re-sends the speed and
// acceleration limits and the last targets, so a replugged Maestro resumes where it was.
bool MaestroServoController::ensureOpenLocked() {
  if (port_) return true;
  const double now = clock_.now();
  if (now < next_attempt_s_) return false;
  try {
    port_ = std::make_unique<SerialPort>(config_.device);
  } catch (const SerialError& error) {
    next_attempt_s_ = now + backoff_s_;
    backoff_s_ = std::min(backoff_s_ * 2, policy_.max_backoff_s);
    setError(error.what(), false);
    return false;
  }
  backoff_s_ = policy_.initial_backoff_s;
  {
    std::lock_guard lock(state_mutex_);
    status_.connected = true;
    status_.error.clear();
    if (ever_connected_) ++status_.reconnects;
  }
  ever_connected_ = true;
  if (!sendLocked(encodeLimits(config_))) return false;
  if (targets_sent_) return sendLocked(encodeTargets(config_, lastTargets()));
  return true;
}

void MaestroServoController::failedLocked(const SerialError& error) {
  if (error.deviceMissing()) {
    port_.reset();
    next_attempt_s_ = clock_.now() + backoff_s_;
    setError(error.what(), false);
    return;
  }
  // Still there but not answering: keep the port, drop any late reply.
  if (port_) port_->discardInput();
  setError(error.what(), true);
}

bool MaestroServoController::sendLocked(const Bytes& bytes) {
  if (!port_) return false;
  try {
    port_->writeAll(bytes);
  } catch (const SerialError& error) {
    failedLocked(error);
    return false;
  }
  std::lock_guard lock(state_mutex_);
  ++status_.commands_sent;
  return true;
}

std::optional<Bytes> MaestroServoController::queryLocked(const Bytes& bytes,
                                                         std::size_t reply_size) {
  if (!ensureOpenLocked() || !sendLocked(bytes)) return std::nullopt;
  try {
    Bytes reply = port_->readExact(reply_size, config_.read_timeout_ms);
    std::lock_guard lock(state_mutex_);
    status_.error.clear();
    return reply;
  } catch (const SerialError& error) {
    failedLocked(error);
    return std::nullopt;
  }
}

bool MaestroServoController::setTargets(const rig::JointPositions& targets_qus) {
  const rig::JointPositions clamped = clampTargets(config_, targets_qus);
  std::lock_guard io(io_mutex_);
  {
    std::lock_guard lock(state_mutex_);
    last_targets_ = clamped;  // re-sent after a reconnect, even if this send fails
  }
  targets_sent_ = true;
  const bool was_open = port_ != nullptr;
  if (!ensureOpenLocked()) return false;
  if (!was_open) return port_ != nullptr;  // the reopen has just sent these targets
  return sendLocked(encodeTargets(config_, clamped));
}

bool MaestroServoController::relax() {
  return setTargets(rig::JointPositions{});
}

std::optional<int> MaestroServoController::position(Joint joint) {
  std::lock_guard io(io_mutex_);
  const auto reply =
      queryLocked(encodeGetPosition(framing_, config_.joint(joint).channel), kPositionReplyBytes);
  if (!reply) return std::nullopt;
  return decodePosition((*reply)[0], (*reply)[1]);
}

std::optional<bool> MaestroServoController::moving() {
  std::lock_guard io(io_mutex_);
  const auto reply = queryLocked(encodeGetMovingState(framing_), kMovingReplyBytes);
  if (!reply) return std::nullopt;
  return decodeMoving((*reply)[0]);
}

std::optional<std::uint16_t> MaestroServoController::readErrors() {
  std::lock_guard io(io_mutex_);
  const auto reply = queryLocked(encodeGetErrors(framing_), kErrorsReplyBytes);
  if (!reply) return std::nullopt;
  const std::uint16_t bits = decodeErrors((*reply)[0], (*reply)[1]);
  std::lock_guard lock(state_mutex_);
  noteErrors(status_, bits);
  return bits;
}

rig::JointPositions MaestroServoController::lastTargets() const {
  std::lock_guard lock(state_mutex_);
  return last_targets_;
}

rig::ServoControllerStatus MaestroServoController::status() const {
  std::lock_guard lock(state_mutex_);
  return status_;
}

void MaestroServoController::applyOnExit() { rig::applyOnExit(*this, config_, clock_); }

}  // namespace vergence::maestro

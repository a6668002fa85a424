// The simulated servo controller: the real codec's bytes into a simulated Maestro, and its
// replies decoded as the real driver decodes them.
#include "vergence/sim/simulated_servo_controller.hpp"

#include <algorithm>

#include "vergence/maestro/error_bits.hpp"
#include "vergence/maestro/protocol.hpp"
#include "vergence/maestro/target_encoding.hpp"

namespace vergence::sim {

std::vector<ServoPhysicsParams> SimulatedServoController::channelParams(
    const ServosConfig& config) {
  int count = maestro::channelCount(config.model);
  for (Joint joint : kAllJoints) count = std::max(count, config.joint(joint).channel + 1);
  std::vector<ServoPhysicsParams> channels(static_cast<std::size_t>(count));
  for (Joint joint : kAllJoints) {
    const JointConfig& j = config.joint(joint);
    ServoPhysicsParams& params = channels[static_cast<std::size_t>(j.channel)];
    params.qus_per_degree = j.qus_per_degree;
    params.slew_deg_s = j.servo_speed_deg_s;
    params.deadband_qus = j.deadband_qus;
    params.initial_qus = j.neutral_qus;  // the rig powers up looking straight ahead
    params.neutral_qus = j.neutral_qus;
  }
  return channels;
}

SimulatedServoController::SimulatedServoController(const ServosConfig& config,
                                                   const rig::Clock& clock,
                                                   std::vector<ServoPhysicsParams> channels,
                                                   bool dry_run)
    : config_(config),
      maestro_(std::make_unique<SimulatedMaestro>(
          clock, channels.empty() ? channelParams(config) : std::move(channels),
          config.device_number)) {
  status_.device = "sim";
  status_.connected = true;
  status_.dry_run = dry_run;
  for (Joint joint : kAllJoints) {
    const int channel = config.joint(joint).channel;
    last_targets_[static_cast<int>(joint)] = maestro_->target(channel);
  }
  std::lock_guard lock(mutex_);
  transact(maestro::encodeLimits(config_));
}

std::vector<std::uint8_t> SimulatedServoController::transact(
    const std::vector<std::uint8_t>& bytes) {
  ++status_.commands_sent;
  return maestro_->receive(bytes);
}

bool SimulatedServoController::setTargets(const rig::JointPositions& targets_qus) {
  const rig::JointPositions clamped = maestro::clampTargets(config_, targets_qus);
  std::lock_guard lock(mutex_);
  transact(maestro::encodeTargets(config_, clamped));
  last_targets_ = clamped;
  return true;
}

bool SimulatedServoController::relax() {
  return setTargets(rig::JointPositions{});
}

std::optional<int> SimulatedServoController::position(Joint joint) {
  std::lock_guard lock(mutex_);
  const auto reply = transact(
      maestro::encodeGetPosition(maestro::framingOf(config_), config_.joint(joint).channel));
  if (reply.size() != maestro::kPositionReplyBytes) return std::nullopt;
  return maestro::decodePosition(reply[0], reply[1]);
}

std::optional<bool> SimulatedServoController::moving() {
  std::lock_guard lock(mutex_);
  const auto reply = transact(maestro::encodeGetMovingState(maestro::framingOf(config_)));
  if (reply.size() != maestro::kMovingReplyBytes) return std::nullopt;
  return maestro::decodeMoving(reply[0]);
}

std::optional<std::uint16_t> SimulatedServoController::readErrors() {
  std::lock_guard lock(mutex_);
  const auto reply = transact(maestro::encodeGetErrors(maestro::framingOf(config_)));
  if (reply.size() != maestro::kErrorsReplyBytes) return std::nullopt;
  const std::uint16_t bits = maestro::decodeErrors(reply[0], reply[1]);
  maestro::noteErrors(status_, bits);
  return bits;
}

rig::JointPositions SimulatedServoController::lastTargets() const {
  std::lock_guard lock(mutex_);
  return last_targets_;
}

rig::ServoControllerStatus SimulatedServoController::status() const {
  std::lock_guard lock(mutex_);
  return status_;
}

}  // namespace vergence::sim

// The simulated Maestro: decodes the serial bytes with the shared codec, executes them on its
// channels' physics at the clock's time, and answers queries with the real reply bytes.
#include "vergence/sim/simulated_maestro.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "vergence/maestro/error_bits.hpp"
#include "vergence/maestro/protocol.hpp"

namespace vergence::sim {

using maestro::Command;

namespace {
constexpr int kMicroMaestroChannels = 6;
}  // namespace

SimulatedMaestro::SimulatedMaestro(const rig::Clock& clock,
                                   std::vector<ServoPhysicsParams> channels, int device_number)
    : clock_(clock), device_number_(device_number) {
  const double start = clock.now();
  channels_.reserve(channels.size());
  for (const ServoPhysicsParams& params : channels) channels_.emplace_back(params, start);
}

std::vector<std::uint8_t> SimulatedMaestro::receive(std::span<const std::uint8_t> bytes) {
  std::lock_guard lock(mutex_);
  if (observer_) observer_(bytes);
  advanceLocked(clock_.now());
  const std::uint64_t errors_before = decoder_.protocolErrors();
  const std::vector<maestro::DecodedCommand> commands = decoder_.feed(bytes);
  if (decoder_.protocolErrors() != errors_before)
    errors_ |= maestro::errorMask(maestro::ErrorBit::SerialProtocol);
  std::vector<std::uint8_t> reply;
  for (const maestro::DecodedCommand& command : commands) executeLocked(command, reply);
  return reply;
}

void SimulatedMaestro::executeLocked(const maestro::DecodedCommand& command,
                                     std::vector<std::uint8_t>& reply) {
  // The Pololu protocol addresses one device on a shared line; others stay silent.
  if (command.wire == maestro::Wire::Pololu && command.device_number != device_number_) return;
  ++commands_;
  auto append = [&reply](const maestro::Bytes& bytes) {
    reply.insert(reply.end(), bytes.begin(), bytes.end());
  };
  auto protocolError = [this] { errors_ |= maestro::errorMask(maestro::ErrorBit::SerialProtocol); };
  switch (command.command) {
    case Command::SetTarget: {
      const int value = command.wire == maestro::Wire::MiniSsc
                            ? maestro::miniSscToQus(command.values[0])
                            : command.values[0];
      if (!validChannel(command.channel)) return protocolError();
      setTargetLocked(command.channel, value);
      return;
    }
    case Command::SetMultipleTargets:
      // Six channels is the Micro Maestro, which does not have this command.
      if (channelCount() == kMicroMaestroChannels) return protocolError();
      if (!validChannel(command.channel + static_cast<int>(command.values.size()) - 1))
        return protocolError();
      for (std::size_t i = 0; i < command.values.size(); ++i)
        setTargetLocked(command.channel + static_cast<int>(i), command.values[i]);
      return;
    case Command::SetSpeed:
      if (!validChannel(command.channel)) return protocolError();
      channels_[command.channel].setSpeed(command.values[0]);
      return;
    case Command::SetAcceleration:
      if (!validChannel(command.channel)) return protocolError();
      channels_[command.channel].setAcceleration(command.values[0]);
      return;
    case Command::GetPosition:
      if (!validChannel(command.channel)) return protocolError();
      append(maestro::encodePositionReply(channels_[command.channel].pulse()));
      return;
    case Command::GetMovingState:
      append(maestro::encodeMovingReply(
          std::any_of(channels_.begin(), channels_.end(),
                      [](const ServoPhysics& c) { return c.pulseMoving(); })));
      return;
    case Command::GetErrors:
      append(maestro::encodeErrorsReply(errors_));
      errors_ = 0;  // reading the errors clears them, as on the device
      return;
    case Command::GoHome:
      for (int channel = 0; channel < channelCount(); ++channel)
        setTargetLocked(channel, channels_[channel].params().home_qus);
      return;
  }
}

// The Maestro clamps every target to the limits in its own settings; 0 turns the pulses off.
void SimulatedMaestro::setTargetLocked(int channel, int target_qus) {
  ServoPhysics& physics = channels_[channel];
  const int clamped =
      target_qus == 0 ? 0
                      : std::clamp(target_qus, physics.params().min_qus, physics.params().max_qus);
  physics.setTarget(clamped);
}

void SimulatedMaestro::advanceLocked(double time_s) const {
  for (ServoPhysics& physics : channels_) physics.advanceTo(time_s);
}

bool SimulatedMaestro::validChannel(int channel) const {
  return channel >= 0 && channel < channelCount();
}

double SimulatedMaestro::hornPosition(int channel) const {
  return hornPositionAt(channel, clock_.now());
}

double SimulatedMaestro::hornPositionAt(int channel, double time_s) const {
  std::lock_guard lock(mutex_);
  advanceLocked(time_s);
  params(channel);  // throws on a channel it does not have
  return channels_[channel].horn();
}

int SimulatedMaestro::pulsePosition(int channel) const {
  std::lock_guard lock(mutex_);
  advanceLocked(clock_.now());
  params(channel);  // throws on a channel it does not have
  return channels_[channel].pulse();
}

int SimulatedMaestro::target(int channel) const {
  std::lock_guard lock(mutex_);
  params(channel);  // throws on a channel it does not have
  return channels_[channel].target();
}

bool SimulatedMaestro::moving() const {
  std::lock_guard lock(mutex_);
  advanceLocked(clock_.now());
  return std::any_of(channels_.begin(), channels_.end(),
                     [](const ServoPhysics& c) { return c.pulseMoving(); });
}

bool SimulatedMaestro::hornMoving(int channel) const {
  std::lock_guard lock(mutex_);
  advanceLocked(clock_.now());
  params(channel);  // throws on a channel it does not have
  return channels_[channel].hornMoving();
}

void SimulatedMaestro::setByteObserver(ByteObserver observer) {
  std::lock_guard lock(mutex_);
  observer_ = std::move(observer);
}

void SimulatedMaestro::raiseErrors(std::uint16_t bits) {
  std::lock_guard lock(mutex_);
  errors_ |= bits;
}

std::uint16_t SimulatedMaestro::errors() const {
  std::lock_guard lock(mutex_);
  return errors_;
}

std::uint64_t SimulatedMaestro::commandsReceived() const {
  std::lock_guard lock(mutex_);
  return commands_;
}

const ServoPhysicsParams& SimulatedMaestro::params(int channel) const {
  if (!validChannel(channel))
    throw std::out_of_range("simulated Maestro has no channel " + std::to_string(channel));
  return channels_[channel].params();
}

}  // namespace vergence::sim

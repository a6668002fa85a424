// Maestro command bytes and replies; see protocol.hpp and Pololu's Maestro user guide, 5.e.
#include "vergence/maestro/protocol.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace vergence::maestro {
namespace {

constexpr int kMaxChannels = 24;

void checkChannel(int channel) {
  if (channel < 0 || channel >= kMaxChannels)
    throw std::invalid_argument("Maestro channel " + std::to_string(channel) + " is outside 0..23");
}

void checkValue(int value) {
  if (value < 0 || value > kMaxValue)
    throw std::invalid_argument("Maestro value " + std::to_string(value) + " is outside 0..16383");
}

// The command byte, preceded by 0xAA and the device number in the Pololu protocol, where the
// command is sent with its MSB cleared.
Bytes header(const Framing& framing, Command command) {
  const auto byte = static_cast<std::uint8_t>(command);
  if (framing.protocol == MaestroProtocol::Pololu) {
    if (framing.device_number < 0 || framing.device_number > 127)
      throw std::invalid_argument("Maestro device number " + std::to_string(framing.device_number) +
                                  " is outside 0..127");
    return {kPololuStart, static_cast<std::uint8_t>(framing.device_number),
            static_cast<std::uint8_t>(byte & 0x7F)};
  }
  return {byte};
}

void appendValue(Bytes& bytes, int value) {
  checkValue(value);
  bytes.push_back(static_cast<std::uint8_t>(value & 0x7F));
  bytes.push_back(static_cast<std::uint8_t>((value >> 7) & 0x7F));
}

Bytes channelValueCommand(const Framing& framing, Command command, int channel, int value) {
  checkChannel(channel);
  Bytes bytes = header(framing, command);
  bytes.push_back(static_cast<std::uint8_t>(channel));
  appendValue(bytes, value);
  return bytes;
}

}  // namespace

Bytes encodeSetTarget(const Framing& framing, int channel, int target_qus) {
  return channelValueCommand(framing, Command::SetTarget, channel, target_qus);
}

Bytes encodeSetMultipleTargets(const Framing& framing, int first_channel,
                               std::span<const int> targets_qus) {
  if (targets_qus.empty())
    throw std::invalid_argument("Set Multiple Targets needs at least one target");
  checkChannel(first_channel);
  checkChannel(first_channel + static_cast<int>(targets_qus.size()) - 1);
  Bytes bytes = header(framing, Command::SetMultipleTargets);
  bytes.push_back(static_cast<std::uint8_t>(targets_qus.size()));
  bytes.push_back(static_cast<std::uint8_t>(first_channel));
  for (int target : targets_qus) appendValue(bytes, target);
  return bytes;
}

Bytes encodeSetSpeed(const Framing& framing, int channel, int speed_units) {
  return channelValueCommand(framing, Command::SetSpeed, channel, speed_units);
}

Bytes encodeSetAcceleration(const Framing& framing, int channel, int accel_units) {
  if (accel_units > 255)
    throw std::invalid_argument("Maestro acceleration " + std::to_string(accel_units) +
                                " is above 255");
  return channelValueCommand(framing, Command::SetAcceleration, channel, accel_units);
}

Bytes encodeGetPosition(const Framing& framing, int channel) {
  checkChannel(channel);
  Bytes bytes = header(framing, Command::GetPosition);
  bytes.push_back(static_cast<std::uint8_t>(channel));
  return bytes;
}

Bytes encodeGetMovingState(const Framing& framing) {
  return header(framing, Command::GetMovingState);
}
Bytes encodeGetErrors(const Framing& framing) {
  return header(framing, Command::GetErrors);
}
Bytes encodeGoHome(const Framing& framing) {
  return header(framing, Command::GoHome);
}

Bytes encodeMiniSsc(int channel, int value) {
  if (channel < 0 || channel > 254)
    throw std::invalid_argument("Mini SSC channel " + std::to_string(channel) +
                                " is outside 0..254");
  if (value < 0 || value > 254)
    throw std::invalid_argument("Mini SSC value " + std::to_string(value) + " is outside 0..254");
  return {kMiniSscStart, static_cast<std::uint8_t>(channel), static_cast<std::uint8_t>(value)};
}

int miniSscToQus(int value, int neutral_qus, int range_qus) {
  return neutral_qus +
         static_cast<int>(std::lround((value - 127) * static_cast<double>(range_qus) / 127.0));
}

int decodePosition(std::uint8_t low, std::uint8_t high) {
  return low | (high << 8);
}

std::uint16_t decodeErrors(std::uint8_t low, std::uint8_t high) {
  return static_cast<std::uint16_t>(low | (high << 8));
}

bool decodeMoving(std::uint8_t byte) {
  return byte != 0;
}

Bytes encodePositionReply(int position_qus) {
  return {static_cast<std::uint8_t>(position_qus & 0xFF),
          static_cast<std::uint8_t>((position_qus >> 8) & 0xFF)};
}

Bytes encodeErrorsReply(std::uint16_t bits) {
  return {static_cast<std::uint8_t>(bits & 0xFF), static_cast<std::uint8_t>(bits >> 8)};
}

Bytes encodeMovingReply(bool moving) {
  return {static_cast<std::uint8_t>(moving ? 1 : 0)};
}

int channelCount(MaestroModel model) {
  switch (model) {
    case MaestroModel::Micro6:
      return 6;
    case MaestroModel::Mini12:
      return 12;
    case MaestroModel::Mini18:
      return 18;
    case MaestroModel::Mini24:
      return 24;
  }
  return 6;
}

bool hasSetMultipleTargets(MaestroModel model) {
  return model != MaestroModel::Micro6;
}

}  // namespace vergence::maestro

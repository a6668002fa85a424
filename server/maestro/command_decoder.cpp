// Streaming Maestro command parser: a state machine fed one byte at a time, as the firmware
// parses its serial input. Bytes that fit no command count as protocol errors.
#include "vergence/maestro/command_decoder.hpp"

namespace vergence::maestro {
namespace {

bool isCommandByte(std::uint8_t byte) {
  return (byte & 0x80) != 0;
}

bool knownCommand(std::uint8_t byte) {
  switch (static_cast<Command>(byte)) {
    case Command::SetTarget:
    case Command::SetSpeed:
    case Command::SetAcceleration:
    case Command::GetPosition:
    case Command::GetMovingState:
    case Command::SetMultipleTargets:
    case Command::GetErrors:
    case Command::GoHome:
      return true;
  }
  return false;
}

int fourteenBit(std::uint8_t low, std::uint8_t high) {
  return (low & 0x7F) | ((high & 0x7F) << 7);
}

}  // namespace

std::vector<DecodedCommand> CommandDecoder::feed(std::span<const std::uint8_t> bytes) {
  std::vector<DecodedCommand> commands;
  for (std::uint8_t byte : bytes) {
    if (auto command = push(byte)) commands.push_back(std::move(*command));
  }
  return commands;
}

std::optional<DecodedCommand> CommandDecoder::push(std::uint8_t byte) {
  switch (state_) {
    case State::Idle:
      if (byte == kPololuStart) {
        current_ = DecodedCommand{};
        current_.wire = Wire::Pololu;
        state_ = State::PololuDevice;
        return std::nullopt;
      }
      if (byte == kMiniSscStart) {
        current_ = DecodedCommand{};
        current_.wire = Wire::MiniSsc;
        data_.clear();
        state_ = State::MiniSsc;
        return std::nullopt;
      }
      if (!isCommandByte(byte)) {
        ++protocol_errors_;  // a data byte with no command before it
        return std::nullopt;
      }
      current_ = DecodedCommand{};
      return startCommand(byte);
    case State::PololuDevice:
      if (isCommandByte(byte)) break;
      current_.device_number = byte;
      state_ = State::PololuCommand;
      return std::nullopt;
    case State::PololuCommand:
      if (isCommandByte(byte)) break;
      return startCommand(static_cast<std::uint8_t>(byte | 0x80));
    case State::Data:
      if (isCommandByte(byte)) break;
      data_.push_back(byte);
      if (static_cast<int>(data_.size()) == expectedDataBytes()) return finish();
      return std::nullopt;
    case State::MiniSsc:
      // Mini SSC values run 0..254, so these bytes may have the MSB set.
      data_.push_back(byte);
      if (data_.size() == 2) {
        current_.channel = data_[0];
        current_.values = {data_[1]};
        state_ = State::Idle;
        return current_;
      }
      return std::nullopt;
  }
  // A command byte cut the packet in progress short: that packet is lost, this one starts.
  ++protocol_errors_;
  state_ = State::Idle;
  return push(byte);
}

std::optional<DecodedCommand> CommandDecoder::startCommand(std::uint8_t command_byte) {
  if (!knownCommand(command_byte)) {
    ++protocol_errors_;
    state_ = State::Idle;
    return std::nullopt;
  }
  current_.command = static_cast<Command>(command_byte);
  data_.clear();
  state_ = State::Data;
  if (expectedDataBytes() == 0) return finish();
  return std::nullopt;
}

int CommandDecoder::expectedDataBytes() const {
  switch (current_.command) {
    case Command::SetTarget:
    case Command::SetSpeed:
    case Command::SetAcceleration:
      return 3;
    case Command::GetPosition:
      return 1;
    case Command::SetMultipleTargets:
      // count, first channel, then two bytes per target; the count is not known at first.
      return data_.empty() ? 2 : 2 + 2 * data_[0];
    case Command::GetMovingState:
    case Command::GetErrors:
    case Command::GoHome:
      return 0;
  }
  return 0;
}

std::optional<DecodedCommand> CommandDecoder::finish() {
  state_ = State::Idle;
  switch (current_.command) {
    case Command::SetTarget:
    case Command::SetSpeed:
    case Command::SetAcceleration:
      current_.channel = data_[0];
      current_.values = {fourteenBit(data_[1], data_[2])};
      break;
    case Command::GetPosition:
      current_.channel = data_[0];
      break;
    case Command::SetMultipleTargets:
      if (data_[0] == 0) {
        ++protocol_errors_;
        return std::nullopt;
      }
      current_.channel = data_[1];
      for (std::size_t i = 2; i + 1 < data_.size(); i += 2)
        current_.values.push_back(fourteenBit(data_[i], data_[i + 1]));
      break;
    case Command::GetMovingState:
    case Command::GetErrors:
    case Command::GoHome:
      break;
  }
  return current_;
}

}  // namespace vergence::maestro

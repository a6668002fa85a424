// A streaming parser of Maestro serial commands, as the device itself parses them: bytes in
// (split anywhere), complete commands out, compact, Pololu and Mini SSC protocols. Used by
// the simulated Maestro and by test peers that check what a driver sent.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "vergence/maestro/protocol.hpp"

namespace vergence::maestro {

enum class Wire { Compact, Pololu, MiniSsc };

struct DecodedCommand {
  Wire wire = Wire::Compact;
  Command command = Command::SetTarget;  // Mini SSC decodes as SetTarget with a raw 0..254 value
  int device_number = -1;                // Pololu protocol only
  int channel = 0;                       // first channel for Set Multiple Targets
  std::vector<int> values;               // targets, speed or acceleration; empty for queries
  bool operator==(const DecodedCommand&) const = default;
};

class CommandDecoder {
 public:
  // Every command completed by these bytes, in order.
  std::vector<DecodedCommand> feed(std::span<const std::uint8_t> bytes);
  // Bytes that fit no command (a data byte with no command, an unknown command byte, a
  // command cut short by the next one): the Maestro flags these as serial protocol errors.
  std::uint64_t protocolErrors() const { return protocol_errors_; }
  bool idle() const { return state_ == State::Idle; }

 private:
  enum class State { Idle, PololuDevice, PololuCommand, Data, MiniSsc };
  std::optional<DecodedCommand> push(std::uint8_t byte);
  std::optional<DecodedCommand> startCommand(std::uint8_t command_byte);
  std::optional<DecodedCommand> finish();
  int expectedDataBytes() const;

  State state_ = State::Idle;
  DecodedCommand current_;
  std::vector<std::uint8_t> data_;
  std::uint64_t protocol_errors_ = 0;
};

}  // namespace vergence::maestro

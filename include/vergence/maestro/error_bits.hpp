// The Maestro's Get Errors bits, named, so a status can say which fault the device reported.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "vergence/rig/servo_controller.hpp"

namespace vergence::maestro {

enum class ErrorBit : int {
  SerialSignal = 0,
  SerialOverrun = 1,
  SerialRxBufferFull = 2,
  SerialCrc = 3,
  SerialProtocol = 4,
  SerialTimeout = 5,
  ScriptStack = 6,
  ScriptCallStack = 7,
  ScriptProgramCounter = 8,
};

inline constexpr std::uint16_t errorMask(ErrorBit bit) {
  return static_cast<std::uint16_t>(1u << static_cast<int>(bit));
}
inline constexpr bool hasError(std::uint16_t bits, ErrorBit bit) {
  return (bits & errorMask(bit)) != 0;
}

// "serial_protocol", ...; an unknown bit n is named "bit_n".
const char* errorBitName(ErrorBit bit);
std::vector<std::string> errorNames(std::uint16_t bits);
// "the Maestro reports: serial_protocol, script_stack" for a status line; empty for 0.
std::string describeErrors(std::uint16_t bits);
// A Get Errors reply into a status (the real and the simulated controller report alike).
void noteErrors(rig::ServoControllerStatus& status, std::uint16_t bits);

}  // namespace vergence::maestro

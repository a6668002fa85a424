// Names of the Maestro's Get Errors bits.
#include "vergence/maestro/error_bits.hpp"

namespace vergence::maestro {

const char* errorBitName(ErrorBit bit) {
  switch (bit) {
    case ErrorBit::SerialSignal:
      return "serial_signal";
    case ErrorBit::SerialOverrun:
      return "serial_overrun";
    case ErrorBit::SerialRxBufferFull:
      return "serial_rx_buffer_full";
    case ErrorBit::SerialCrc:
      return "serial_crc";
    case ErrorBit::SerialProtocol:
      return "serial_protocol";
    case ErrorBit::SerialTimeout:
      return "serial_timeout";
    case ErrorBit::ScriptStack:
      return "script_stack";
    case ErrorBit::ScriptCallStack:
      return "script_call_stack";
    case ErrorBit::ScriptProgramCounter:
      return "script_program_counter";
  }
  return "unknown";
}

std::vector<std::string> errorNames(std::uint16_t bits) {
  std::vector<std::string> names;
  for (int bit = 0; bit < 16; ++bit) {
    if ((bits & (1u << bit)) == 0) continue;
    if (bit <= static_cast<int>(ErrorBit::ScriptProgramCounter))
      names.emplace_back(errorBitName(static_cast<ErrorBit>(bit)));
    else
      names.push_back("bit_" + std::to_string(bit));
  }
  return names;
}

std::string describeErrors(std::uint16_t bits) {
  if (bits == 0) return {};
  std::string text = "the Maestro reports:";
  const char* separator = " ";
  for (const std::string& name : errorNames(bits)) {
    text += separator + name;
    separator = ", ";
  }
  return text;
}

void noteErrors(rig::ServoControllerStatus& status, std::uint16_t bits) {
  status.error_bits = bits;
  status.errors = errorNames(bits);
  status.errors_description = describeErrors(bits);
  status.errors_seen_bits |= bits;
  ++status.error_polls;
}

}  // namespace vergence::maestro

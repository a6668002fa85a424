// Fuzz target: what comes back over the Maestro's serial line. Reply bytes (Get Position, Get
// Errors, Get Moving State) decode to values in range that encode back to the same bytes, and
// error bits are named one for one; the streaming command decoder (the simulated Maestro's
// parser) gives the same commands however the bytes are split, each value within its wire width,
// and a command it decodes re-encodes to the bytes the encoder would send.
#include <bit>
#include <cstdint>
#include <span>
#include <vector>

#include "fuzz_check.hpp"
#include "vergence/maestro/command_decoder.hpp"
#include "vergence/maestro/error_bits.hpp"
#include "vergence/maestro/protocol.hpp"

using namespace vergence::maestro;

namespace {

void checkReplies(std::span<const std::uint8_t> bytes) {
  for (std::size_t i = 0; i + 1 < bytes.size(); i += 2) {
    const std::uint8_t low = bytes[i], high = bytes[i + 1];
    const int position = decodePosition(low, high);
    FUZZ_CHECK(position >= 0 && position <= 0xFFFF, "a position reply outside 16 bits");
    FUZZ_CHECK(encodePositionReply(position) == (Bytes{low, high}), "position reply does not round-trip");

    const std::uint16_t bits = decodeErrors(low, high);
    FUZZ_CHECK(encodeErrorsReply(bits) == (Bytes{low, high}), "errors reply does not round-trip");
    const std::vector<std::string> names = errorNames(bits);
    FUZZ_CHECK(static_cast<int>(names.size()) == std::popcount(bits), "not one name per error bit");
    FUZZ_CHECK(describeErrors(bits).empty() == (bits == 0), "an error description for no error, or none for one");
    vergence::rig::ServoControllerStatus status;
    noteErrors(status, bits);
    FUZZ_CHECK(status.error_bits == bits && status.errors == names, "noteErrors does not report the reply");
  }
  for (const std::uint8_t byte : bytes) {
    FUZZ_CHECK(encodeMovingReply(decodeMoving(byte)) == (Bytes{static_cast<std::uint8_t>(byte != 0)}),
               "moving reply is not 'any non-zero byte moves'");
  }
}

void checkCommand(const DecodedCommand& command) {
  if (command.wire == Wire::MiniSsc) {
    FUZZ_CHECK(command.values.size() == 1 && command.values[0] >= 0 && command.values[0] <= 0xFF,
               "a Mini SSC value outside a byte");
    return;
  }
  FUZZ_CHECK(command.channel >= 0 && command.channel <= 0x7F, "a channel outside a 7-bit data byte");
  for (const int value : command.values) {
    FUZZ_CHECK(value >= 0 && value <= kMaxValue, "a decoded value outside 14 bits");
  }
  if (command.wire == Wire::Compact && command.command == Command::SetTarget && command.channel <= 23) {
    // What the driver would send for this target is exactly what was decoded.
    CommandDecoder again;
    const auto decoded = again.feed(encodeSetTarget(Framing{}, command.channel, command.values.at(0)));
    FUZZ_CHECK(decoded.size() == 1 && decoded[0] == command, "Set Target does not round-trip");
  }
}

void checkDecoder(std::span<const std::uint8_t> bytes) {
  CommandDecoder whole;
  const std::vector<DecodedCommand> commands = whole.feed(bytes);
  for (const DecodedCommand& command : commands) checkCommand(command);

  // The serial port hands bytes over in any chunks: a split anywhere changes nothing.
  const std::size_t split = bytes.empty() ? 0 : bytes[0] % (bytes.size() + 1);
  CommandDecoder chunked;
  std::vector<DecodedCommand> again = chunked.feed(bytes.first(split));
  for (auto& command : chunked.feed(bytes.subspan(split))) again.push_back(std::move(command));
  FUZZ_CHECK(again == commands, "the commands depend on how the bytes were split");
  FUZZ_CHECK(chunked.protocolErrors() == whole.protocolErrors(), "protocol errors depend on the split");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);
  checkReplies(bytes);
  checkDecoder(bytes);
  return 0;
}

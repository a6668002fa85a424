// The Pololu Maestro's serial command bytes (compact, Pololu and Mini SSC protocols) and reply
// decoding: pure functions, no I/O. Values are 14-bit, sent as two 7-bit halves, low first;
// replies (Get Position, Get Errors) are two full bytes, low byte first.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "vergence/config/config.hpp"

namespace vergence::maestro {

using Bytes = std::vector<std::uint8_t>;

// Compact-protocol command bytes; the Pololu protocol sends them with the MSB cleared.
enum class Command : std::uint8_t {
  SetTarget = 0x84,
  SetSpeed = 0x87,
  SetAcceleration = 0x89,
  GetPosition = 0x90,
  GetMovingState = 0x93,
  SetMultipleTargets = 0x9F,  // Mini Maestro 12/18/24 only
  GetErrors = 0xA1,
  GoHome = 0xA2,
};

inline constexpr std::uint8_t kPololuStart = 0xAA;
inline constexpr std::uint8_t kMiniSscStart = 0xFF;
inline constexpr int kMaxValue = 0x3FFF;  // 14 bits

// How a command is framed on the wire.
struct Framing {
  MaestroProtocol protocol = MaestroProtocol::Compact;
  int device_number = 12;  // Pololu protocol only; the Maestro's default
};

// Throws std::invalid_argument on a channel outside 0..23 or a value outside 0..16383.
Bytes encodeSetTarget(const Framing& framing, int channel, int target_qus);
// Targets for channels first_channel, first_channel + 1, ...
Bytes encodeSetMultipleTargets(const Framing& framing, int first_channel,
                               std::span<const int> targets_qus);
Bytes encodeSetSpeed(const Framing& framing, int channel, int speed_units);
Bytes encodeSetAcceleration(const Framing& framing, int channel, int accel_units);
Bytes encodeGetPosition(const Framing& framing, int channel);
Bytes encodeGetMovingState(const Framing& framing);
Bytes encodeGetErrors(const Framing& framing);
Bytes encodeGoHome(const Framing& framing);
// Mini SSC: 0xFF, channel, value 0..254 (127 = the channel's 8-bit neutral).
Bytes encodeMiniSsc(int channel, int value);
// The Maestro's Mini SSC mapping: neutral + (value - 127) / 127 * range, in qus.
int miniSscToQus(int value, int neutral_qus = 6000, int range_qus = 1905);

// Replies. Number of bytes each query answers with.
inline constexpr int kPositionReplyBytes = 2;
inline constexpr int kMovingReplyBytes = 1;
inline constexpr int kErrorsReplyBytes = 2;
// Two full bytes, low first (not 7-bit halves: the seed's bug).
int decodePosition(std::uint8_t low, std::uint8_t high);
std::uint16_t decodeErrors(std::uint8_t low, std::uint8_t high);
bool decodeMoving(std::uint8_t byte);
Bytes encodePositionReply(int position_qus);
Bytes encodeErrorsReply(std::uint16_t bits);
Bytes encodeMovingReply(bool moving);

// The number of channels of a model (Micro 6, Mini 12/18/24) and whether it has
// Set Multiple Targets.
int channelCount(MaestroModel model);
bool hasSetMultipleTargets(MaestroModel model);

}  // namespace vergence::maestro

// Byte-exact tests of the Maestro codec against the examples in Pololu's Maestro user guide
// (section 5.e, "Serial Servo Commands") and the reply formats it documents.
#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "vergence/maestro/error_bits.hpp"
#include "vergence/maestro/protocol.hpp"

namespace vergence::maestro {
namespace {

const Framing kCompact{MaestroProtocol::Compact, 12};
const Framing kPololu{MaestroProtocol::Pololu, 12};

TEST(MaestroProtocol, SetTargetCompactMatchesTheGuide) {
  // The guide: channel 2 to 1500 us = 6000 qus = 0x84, 0x02, 0x70, 0x2E.
  EXPECT_EQ(encodeSetTarget(kCompact, 2, 6000), (Bytes{0x84, 0x02, 0x70, 0x2E}));
}

TEST(MaestroProtocol, SetTargetPololuMatchesTheGuide) {
  // 0xAA, device 12, the command with its MSB cleared, then the same data bytes.
  EXPECT_EQ(encodeSetTarget(kPololu, 2, 6000), (Bytes{0xAA, 0x0C, 0x04, 0x02, 0x70, 0x2E}));
  EXPECT_EQ(encodeSetTarget(Framing{MaestroProtocol::Pololu, 1}, 0, 6000),
            (Bytes{0xAA, 0x01, 0x04, 0x00, 0x70, 0x2E}));
}

TEST(MaestroProtocol, SetSpeedMatchesTheGuide) {
  // The guide: 0x87, 0x05, 0x0C, 0x01 sets channel 5's speed to 140 (3.5 us/ms).
  EXPECT_EQ(encodeSetSpeed(kCompact, 5, 140), (Bytes{0x87, 0x05, 0x0C, 0x01}));
  EXPECT_EQ(encodeSetSpeed(kPololu, 5, 140), (Bytes{0xAA, 0x0C, 0x07, 0x05, 0x0C, 0x01}));
}

TEST(MaestroProtocol, SetAccelerationUsesTwoSevenBitHalves) {
  EXPECT_EQ(encodeSetAcceleration(kCompact, 1, 255), (Bytes{0x89, 0x01, 0x7F, 0x01}));
  EXPECT_EQ(encodeSetAcceleration(kPololu, 1, 4), (Bytes{0xAA, 0x0C, 0x09, 0x01, 0x04, 0x00}));
  EXPECT_THROW(encodeSetAcceleration(kCompact, 1, 256), std::invalid_argument);
}

TEST(MaestroProtocol, SetMultipleTargets) {
  // Count, first channel, then each target low half first: 6000 -> 70 2E, 7000 -> 58 36.
  const std::vector<int> targets{6000, 7000};
  EXPECT_EQ(encodeSetMultipleTargets(kCompact, 3, targets),
            (Bytes{0x9F, 0x02, 0x03, 0x70, 0x2E, 0x58, 0x36}));
  EXPECT_EQ(encodeSetMultipleTargets(kPololu, 3, targets),
            (Bytes{0xAA, 0x0C, 0x1F, 0x02, 0x03, 0x70, 0x2E, 0x58, 0x36}));
  EXPECT_THROW(encodeSetMultipleTargets(kCompact, 23, targets),
               std::invalid_argument);  // 23 ok, 24 not
  EXPECT_NO_THROW(encodeSetMultipleTargets(kCompact, 22, std::vector<int>{1, 2}));
}

TEST(MaestroProtocol, Queries) {
  EXPECT_EQ(encodeGetPosition(kCompact, 3), (Bytes{0x90, 0x03}));
  EXPECT_EQ(encodeGetPosition(kPololu, 3), (Bytes{0xAA, 0x0C, 0x10, 0x03}));
  EXPECT_EQ(encodeGetMovingState(kCompact), (Bytes{0x93}));
  EXPECT_EQ(encodeGetMovingState(kPololu), (Bytes{0xAA, 0x0C, 0x13}));
  EXPECT_EQ(encodeGetErrors(kCompact), (Bytes{0xA1}));
  EXPECT_EQ(encodeGetErrors(kPololu), (Bytes{0xAA, 0x0C, 0x21}));
  EXPECT_EQ(encodeGoHome(kCompact), (Bytes{0xA2}));
  EXPECT_EQ(encodeGoHome(kPololu), (Bytes{0xAA, 0x0C, 0x22}));
}

TEST(MaestroProtocol, OffIsTargetZero) {
  EXPECT_EQ(encodeSetTarget(kCompact, 0, 0), (Bytes{0x84, 0x00, 0x00, 0x00}));
}

TEST(MaestroProtocol, FourteenBitLimits) {
  EXPECT_EQ(encodeSetTarget(kCompact, 0, 16383), (Bytes{0x84, 0x00, 0x7F, 0x7F}));
  EXPECT_THROW(encodeSetTarget(kCompact, 0, 16384), std::invalid_argument);
  EXPECT_THROW(encodeSetTarget(kCompact, 0, -1), std::invalid_argument);
  EXPECT_THROW(encodeSetTarget(kCompact, 24, 6000), std::invalid_argument);
  EXPECT_THROW(encodeSetTarget(Framing{MaestroProtocol::Pololu, 128}, 0, 6000),
               std::invalid_argument);
}

TEST(MaestroProtocol, MiniSscIsStartChannelValueInThatOrder) {
  // The seed's helper swapped channel and target; 0xFF, channel, value is the order.
  EXPECT_EQ(encodeMiniSsc(2, 200), (Bytes{0xFF, 0x02, 0xC8}));
  EXPECT_THROW(encodeMiniSsc(2, 255), std::invalid_argument);
  EXPECT_EQ(miniSscToQus(127), 6000);
  EXPECT_EQ(miniSscToQus(0), 6000 - 1905);
  EXPECT_EQ(miniSscToQus(254), 6000 + 1905);
}

TEST(MaestroProtocol, PositionReplyIsTwoFullBytesLowFirst) {
  // 6000 qus = 0x1770 arrives as 0x70, 0x17; the seed's (high << 7) | low read 3056.
  EXPECT_EQ(decodePosition(0x70, 0x17), 6000);
  EXPECT_NE(decodePosition(0x70, 0x17), (0x17 << 7) | 0x70);
  EXPECT_EQ(decodePosition(0x40, 0x1F), 8000);  // a low byte with its MSB clear...
  EXPECT_EQ(decodePosition(0x80, 0x0F), 3968);  // ...and one with it set: full bytes
  EXPECT_EQ(encodePositionReply(8000), (Bytes{0x40, 0x1F}));
  for (int qus : {0, 1, 255, 256, 3968, 5984, 8000, 16383})
    EXPECT_EQ(decodePosition(encodePositionReply(qus)[0], encodePositionReply(qus)[1]), qus);
}

TEST(MaestroProtocol, ErrorsReplyAndNames) {
  EXPECT_EQ(decodeErrors(0x10, 0x01), 0x0110);
  EXPECT_EQ(encodeErrorsReply(0x0110), (Bytes{0x10, 0x01}));
  const auto bits = decodeErrors(0x10, 0x01);
  EXPECT_TRUE(hasError(bits, ErrorBit::SerialProtocol));
  EXPECT_TRUE(hasError(bits, ErrorBit::ScriptProgramCounter));
  EXPECT_FALSE(hasError(bits, ErrorBit::SerialSignal));
  EXPECT_EQ(errorNames(bits),
            (std::vector<std::string>{"serial_protocol", "script_program_counter"}));
  EXPECT_EQ(errorNames(0x0001), (std::vector<std::string>{"serial_signal"}));
  EXPECT_EQ(errorNames(0x0002), (std::vector<std::string>{"serial_overrun"}));
  EXPECT_EQ(errorNames(0x0004), (std::vector<std::string>{"serial_rx_buffer_full"}));
  EXPECT_EQ(errorNames(0x0008), (std::vector<std::string>{"serial_crc"}));
  EXPECT_EQ(errorNames(0x0020), (std::vector<std::string>{"serial_timeout"}));
  EXPECT_EQ(errorNames(0x0040), (std::vector<std::string>{"script_stack"}));
  EXPECT_EQ(errorNames(0x0080), (std::vector<std::string>{"script_call_stack"}));
  EXPECT_EQ(errorNames(0x8000), (std::vector<std::string>{"bit_15"}));
  EXPECT_TRUE(errorNames(0).empty());
  EXPECT_EQ(describeErrors(bits), "the Maestro reports: serial_protocol, script_program_counter");
  EXPECT_EQ(describeErrors(0), "");
}

TEST(MaestroProtocol, MovingReply) {
  EXPECT_TRUE(decodeMoving(0x01));
  EXPECT_FALSE(decodeMoving(0x00));
  EXPECT_EQ(encodeMovingReply(true), (Bytes{0x01}));
}

TEST(MaestroProtocol, Models) {
  EXPECT_EQ(channelCount(MaestroModel::Micro6), 6);
  EXPECT_EQ(channelCount(MaestroModel::Mini24), 24);
  EXPECT_FALSE(hasSetMultipleTargets(MaestroModel::Micro6));
  EXPECT_TRUE(hasSetMultipleTargets(MaestroModel::Mini12));
}

}  // namespace
}  // namespace vergence::maestro

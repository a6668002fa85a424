// The streaming command decoder: both protocols, packets split anywhere, and protocol errors.
#include <gtest/gtest.h>

#include <vector>

#include "vergence/maestro/command_decoder.hpp"
#include "vergence/maestro/protocol.hpp"

namespace vergence::maestro {
namespace {

const Framing kCompact{MaestroProtocol::Compact, 12};
const Framing kPololu{MaestroProtocol::Pololu, 12};

Bytes concat(std::initializer_list<Bytes> parts) {
  Bytes all;
  for (const Bytes& p : parts) all.insert(all.end(), p.begin(), p.end());
  return all;
}

TEST(MaestroDecoder, DecodesEveryCompactCommand) {
  const Bytes stream =
      concat({encodeSetTarget(kCompact, 2, 6000), encodeSetSpeed(kCompact, 5, 140),
              encodeSetAcceleration(kCompact, 1, 7), encodeGetPosition(kCompact, 3),
              encodeGetMovingState(kCompact), encodeGetErrors(kCompact), encodeGoHome(kCompact),
              encodeSetMultipleTargets(kCompact, 0, std::vector<int>{4000, 5000, 8000})});
  CommandDecoder decoder;
  const auto commands = decoder.feed(stream);
  ASSERT_EQ(commands.size(), 8u);
  EXPECT_EQ(commands[0], (DecodedCommand{Wire::Compact, Command::SetTarget, -1, 2, {6000}}));
  EXPECT_EQ(commands[1], (DecodedCommand{Wire::Compact, Command::SetSpeed, -1, 5, {140}}));
  EXPECT_EQ(commands[2], (DecodedCommand{Wire::Compact, Command::SetAcceleration, -1, 1, {7}}));
  EXPECT_EQ(commands[3], (DecodedCommand{Wire::Compact, Command::GetPosition, -1, 3, {}}));
  EXPECT_EQ(commands[4].command, Command::GetMovingState);
  EXPECT_EQ(commands[5].command, Command::GetErrors);
  EXPECT_EQ(commands[6].command, Command::GoHome);
  EXPECT_EQ(
      commands[7],
      (DecodedCommand{Wire::Compact, Command::SetMultipleTargets, -1, 0, {4000, 5000, 8000}}));
  EXPECT_EQ(decoder.protocolErrors(), 0u);
  EXPECT_TRUE(decoder.idle());
}

TEST(MaestroDecoder, DecodesPololuProtocolWithDeviceNumber) {
  CommandDecoder decoder;
  const auto commands = decoder.feed(concat(
      {encodeSetTarget(kPololu, 2, 6000), encodeGetErrors(Framing{MaestroProtocol::Pololu, 7})}));
  ASSERT_EQ(commands.size(), 2u);
  EXPECT_EQ(commands[0], (DecodedCommand{Wire::Pololu, Command::SetTarget, 12, 2, {6000}}));
  EXPECT_EQ(commands[1].wire, Wire::Pololu);
  EXPECT_EQ(commands[1].device_number, 7);
  EXPECT_EQ(commands[1].command, Command::GetErrors);
}

TEST(MaestroDecoder, PacketsSplitAtEveryByteDecodeTheSame) {
  const Bytes stream = concat({encodeSetMultipleTargets(kPololu, 1, std::vector<int>{6000, 7000}),
                               encodeSetTarget(kCompact, 3, 3968), encodeMiniSsc(1, 254),
                               encodeGetPosition(kPololu, 0)});
  CommandDecoder whole;
  const auto expected = whole.feed(stream);
  ASSERT_EQ(expected.size(), 4u);
  for (std::size_t split = 1; split < stream.size(); ++split) {
    CommandDecoder decoder;
    auto first = decoder.feed(std::span(stream).first(split));
    const auto rest = decoder.feed(std::span(stream).subspan(split));
    first.insert(first.end(), rest.begin(), rest.end());
    EXPECT_EQ(first, expected) << "split at " << split;
  }
  CommandDecoder bytewise;
  std::vector<DecodedCommand> one_by_one;
  for (std::uint8_t byte : stream)
    for (auto& c : bytewise.feed(std::span(&byte, 1))) one_by_one.push_back(c);
  EXPECT_EQ(one_by_one, expected);
}

TEST(MaestroDecoder, MiniSscValuesMayHaveTheirTopBitSet) {
  CommandDecoder decoder;
  const auto commands = decoder.feed(encodeMiniSsc(2, 200));
  ASSERT_EQ(commands.size(), 1u);
  EXPECT_EQ(commands[0], (DecodedCommand{Wire::MiniSsc, Command::SetTarget, -1, 2, {200}}));
  EXPECT_EQ(decoder.protocolErrors(), 0u);
}

TEST(MaestroDecoder, ACommandCutShortIsAProtocolErrorAndTheNextOneStillDecodes) {
  CommandDecoder decoder;
  Bytes stream{0x84, 0x02, 0x70};  // Set Target missing its high half
  const Bytes next = encodeSetTarget(kCompact, 1, 5000);
  stream.insert(stream.end(), next.begin(), next.end());
  const auto commands = decoder.feed(stream);
  ASSERT_EQ(commands.size(), 1u);
  EXPECT_EQ(commands[0].channel, 1);
  EXPECT_EQ(commands[0].values, std::vector<int>{5000});
  EXPECT_EQ(decoder.protocolErrors(), 1u);
}

TEST(MaestroDecoder, StrayDataAndUnknownCommandsAreProtocolErrors) {
  CommandDecoder decoder;
  EXPECT_TRUE(decoder.feed(Bytes{0x05}).empty());
  EXPECT_EQ(decoder.protocolErrors(), 1u);
  EXPECT_TRUE(decoder.feed(Bytes{0xB0}).empty());  // not a Maestro servo command
  EXPECT_EQ(decoder.protocolErrors(), 2u);
  EXPECT_TRUE(decoder.feed(Bytes{0x9F, 0x00, 0x00}).empty());  // zero targets
  EXPECT_EQ(decoder.protocolErrors(), 3u);
  EXPECT_EQ(decoder.feed(encodeGetErrors(kCompact)).size(), 1u);
}

}  // namespace
}  // namespace vergence::maestro

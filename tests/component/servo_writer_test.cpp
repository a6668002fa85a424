// The servo writer in front of the real termios driver and a pty peer: a device that takes its
// time never holds up the caller, only the newest targets are written, a vanished device is
// reopened by the writer itself, Get Errors reaches the status about once a second, and the
// watchdog holds the head when the loop goes silent.
#include "vergence/rig/servo_writer.hpp"

#include <gtest/gtest.h>

#include <future>

#include "component/serial_pty_peer.hpp"
#include "vergence/maestro/error_bits.hpp"
#include "vergence/maestro/maestro_servo_controller.hpp"

namespace vergence::rig {
namespace {

using maestro::Command;
using maestro::DecodedCommand;
using testing::PtyPeer;
using testing::TempDir;

// Bounded polling for something another thread does (never a timing threshold: the bound is
// only there so that a broken writer fails instead of hanging).
bool eventually(const std::function<bool()>& condition) {
  for (int i = 0; i < 1000; ++i) {
    if (condition()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return condition();
}

std::vector<JointPositions> targetsSent(const std::vector<DecodedCommand>& commands) {
  std::vector<JointPositions> sets;
  JointPositions current{};
  int seen = 0;
  for (const DecodedCommand& c : commands) {
    if (c.command != Command::SetTarget || c.channel > 3) continue;
    current[c.channel] = c.values[0];
    if (++seen % 4 == 0) sets.push_back(current);  // one Set Target per joint, channels 0..3
  }
  return sets;
}

// Everything written so far has reached the peer: a read-back is a round trip behind it.
void sync(ServoWriter& writer) {
  writer.requestReadback();
  ASSERT_TRUE(writer.waitIdle());
  ASSERT_TRUE(writer.takeReadback().has_value());
}

class ServoWriterTest : public ::testing::Test {
 protected:
  ServoWriterTest() : link(dir.path() / "ttyMaestro"), peer(std::make_unique<PtyPeer>(link)) {
    for (Joint joint : kAllJoints) config.joint(joint).channel = static_cast<int>(joint);
    config.device = link.string();
    config.read_timeout_ms = 60000;  // a slow device is slow for as long as the test holds it
  }
  std::unique_ptr<ServoWriter> makeWriter(ServoWriterOptions options = {}) {
    auto device = std::make_unique<maestro::MaestroServoController>(
        config, clock, maestro::ReconnectPolicy{1.0, 4.0});
    return std::make_unique<ServoWriter>(std::move(device), config, clock, options);
  }

  TempDir dir;
  std::filesystem::path link;
  std::unique_ptr<PtyPeer> peer;
  ServosConfig config;
  SimulatedClock clock;
};

TEST_F(ServoWriterTest, ASlowDeviceNeverHoldsUpTheCallerAndOnlyTheNewestTargetsAreWritten) {
  peer->holdReplies(true);
  auto writer = makeWriter();
  // The writer's first Get Errors poll is now waiting on the device, which does not answer.
  ASSERT_TRUE(peer->waitForCommands([](const auto& commands) {
    return !commands.empty() && commands.back().command == Command::GetErrors;
  }));
  // 50 hand-overs while the writer is stuck: each returns (on another thread, so that a
  // writer that blocked the caller fails here instead of hanging the test).
  auto handing = std::async(std::launch::async, [&] {
    for (int i = 0; i < 50; ++i) writer->setTargets({5000 + i, 6000, 9000, 0});
  });
  ASSERT_EQ(handing.wait_for(std::chrono::seconds(10)), std::future_status::ready)
      << "setTargets waited on the device";
  // Clamped at once, before anything was written: 9000 is above left's max_qus.
  EXPECT_EQ(writer->lastTargets(), (JointPositions{5049, 6000, 8000, 0}));
  EXPECT_TRUE(targetsSent(peer->commands()).empty());

  peer->holdReplies(false);  // the device answers at last
  sync(*writer);
  const auto sent = targetsSent(peer->commands());
  ASSERT_EQ(sent.size(), 1u) << "the overtaken targets were written too";
  EXPECT_EQ(sent[0], (JointPositions{5049, 6000, 8000, 0}));
  EXPECT_EQ(writer->status().targets_handed, 50u);
  EXPECT_EQ(writer->status().targets_coalesced, 49u);
}

TEST_F(ServoWriterTest, AVanishedDeviceIsReopenedByTheWriterWithoutTheCallersHelp) {
  auto writer = makeWriter();
  writer->setTargets({6000, 6000, 6000, 6000});
  ASSERT_TRUE(writer->waitIdle());
  peer->hangUp();  // unplugged
  writer->setTargets({7000, 6000, 6000, 6000});
  ASSERT_TRUE(writer->waitIdle());
  EXPECT_FALSE(writer->status().connected);
  EXPECT_FALSE(writer->setTargets({7100, 6000, 6000, 6000}));  // returns at once: not there

  peer = std::make_unique<PtyPeer>(link);  // plugged in again
  clock.advance(5.0);                      // past the backoff and the next Get Errors poll
  // Nobody calls the writer now: it reopens on its own, sends the limits and the newest targets.
  ASSERT_TRUE(
      peer->waitForCommands([](const auto& commands) { return !targetsSent(commands).empty(); }));
  EXPECT_EQ(targetsSent(peer->commands()).front(), (JointPositions{7100, 6000, 6000, 6000}));
  ASSERT_TRUE(eventually([&] { return writer->status().connected; }));
  EXPECT_EQ(writer->status().reconnects, 1u);
}

TEST_F(ServoWriterTest, GetErrorsIsPolledAboutOnceASecondAndNamedInTheStatus) {
  auto writer = makeWriter();
  ASSERT_TRUE(eventually([&] { return writer->status().error_polls == 1; }));
  EXPECT_EQ(writer->status().error_bits, 0);
  const std::uint16_t bits = maestro::errorMask(maestro::ErrorBit::SerialProtocol) |
                             maestro::errorMask(maestro::ErrorBit::SerialRxBufferFull);
  peer->setErrors(bits);
  clock.advance(0.5);  // not yet a second: no poll
  writer->setTargets({6000, 6000, 6000, 6000});
  ASSERT_TRUE(writer->waitIdle());
  EXPECT_EQ(writer->status().error_polls, 1u);
  clock.advance(0.6);
  ASSERT_TRUE(eventually([&] { return writer->status().error_polls == 2; }));
  ServoControllerStatus status = writer->status();
  EXPECT_EQ(status.error_bits, bits);
  EXPECT_EQ(status.errors, (std::vector<std::string>{"serial_rx_buffer_full", "serial_protocol"}));
  EXPECT_EQ(status.errors_description,
            "the Maestro reports: serial_rx_buffer_full, serial_protocol");
  peer->setErrors(0);  // the fault is over (a real Maestro clears them as they are read)
  clock.advance(1.5);
  ASSERT_TRUE(eventually([&] { return writer->status().error_polls == 3; }));
  status = writer->status();
  EXPECT_EQ(status.error_bits, 0);
  EXPECT_TRUE(status.errors.empty());
  EXPECT_EQ(status.errors_seen_bits, bits);  // what happened stays on record
}

TEST_F(ServoWriterTest, TheWatchdogHoldsThePulsesWhereTheyAreAndTheLoopRecoversIt) {
  ServoWriterOptions options;
  options.watchdog_s = 0.5;
  auto writer = makeWriter(options);
  writer->setTargets({7000, 6000, 6000, 6000});
  ASSERT_TRUE(peer->waitForCommands([](const auto& c) { return !targetsSent(c).empty(); }));
  // The Maestro is still on its way (speed limits): its pulse for pan is at 6500 for now.
  peer->setPosition(0, 6500);
  clock.advance(0.4);
  writer->loopAlive();
  clock.advance(0.4);  // 0.4 s of silence: within the limit
  ASSERT_TRUE(writer->waitIdle());
  std::this_thread::sleep_for(std::chrono::milliseconds(50));  // a few writer wakes
  EXPECT_FALSE(writer->status().watchdog_tripped);
  peer->clear();
  clock.advance(0.2);  // 0.6 s: the loop is stuck
  ASSERT_TRUE(eventually([&] { return writer->status().watchdog_tripped; }));
  // Every pulse read, then sent back as the targets: the ramp stops where it is.
  ASSERT_TRUE(peer->waitForCommands([](const auto& c) { return !targetsSent(c).empty(); }));
  const auto commands = peer->commands();
  ASSERT_GE(commands.size(), 8u);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(commands[i].command, Command::GetPosition) << i;
  EXPECT_EQ(targetsSent(commands).front(), (JointPositions{6500, 6000, 6000, 6000}));
  ASSERT_TRUE(writer->waitIdle());
  const auto held = writer->takeReadback();
  ASSERT_TRUE(held.has_value());
  EXPECT_TRUE(held->held);
  EXPECT_EQ(held->for_targets, (JointPositions{7000, 6000, 6000, 6000}));
  EXPECT_EQ(held->positions, (JointPositions{6500, 6000, 6000, 6000}));
  EXPECT_EQ(writer->status().watchdog_trips, 1u);

  writer->loopAlive();  // the loop is back
  EXPECT_FALSE(writer->status().watchdog_tripped);
  writer->setTargets({6200, 6000, 6000, 6000});
  sync(*writer);
  EXPECT_EQ(targetsSent(peer->commands()).back(), (JointPositions{6200, 6000, 6000, 6000}));
}

TEST_F(ServoWriterTest, TargetsAloneDoNotArmTheWatchdog) {
  ServoWriterOptions options;
  options.watchdog_s = 0.5;
  auto writer = makeWriter(options);
  writer->setTargets({6000, 6000, 6000, 6000});  // the loop's start, before its first cycle ends
  ASSERT_TRUE(eventually([&] { return writer->status().error_polls == 1; }));
  clock.advance(2.0);  // a first cycle with a slow full-frame face search
  ASSERT_TRUE(eventually([&] { return writer->status().error_polls == 2; }));
  EXPECT_EQ(writer->status().watchdog_trips, 0u);
  writer->loopAlive();  // the first cycle is done: from now on the watchdog is armed
  clock.advance(2.0);
  ASSERT_TRUE(eventually([&] { return writer->status().watchdog_trips == 1; }));
}

TEST_F(ServoWriterTest, AStoppedLoopIsNotAStuckOne) {
  ServoWriterOptions options;
  options.watchdog_s = 0.5;
  auto writer = makeWriter(options);
  ASSERT_TRUE(eventually([&] { return writer->status().error_polls == 1; }));  // at 0 s
  writer->loopAlive();
  writer->loopStopped();  // a stop, or a failure the loop handles itself
  clock.advance(2.0);
  writer->loopAlive();  // alive again
  writer->setTargets({6000, 6000, 6000, 6000});
  ASSERT_TRUE(writer->waitIdle());
  writer->loopStopped();
  ASSERT_TRUE(eventually([&] { return writer->status().error_polls >= 2; }));
  clock.advance(2.0);
  // The round that polls at 4 s looks at the watchdog first.
  ASSERT_TRUE(eventually([&] { return writer->status().error_polls >= 3; }));
  EXPECT_FALSE(writer->status().watchdog_tripped);
  EXPECT_EQ(writer->status().watchdog_trips, 0u);
}

TEST_F(ServoWriterTest, ReadBackReportsThePulsesAfterTheTargetsWereWritten) {
  auto writer = makeWriter();
  writer->setTargets({7500, 6000, 6000, 6000});
  writer->requestReadback();
  ASSERT_TRUE(writer->waitIdle());
  auto readback = writer->takeReadback();
  ASSERT_TRUE(readback.has_value());
  EXPECT_FALSE(readback->held);
  EXPECT_EQ(readback->for_targets, (JointPositions{7500, 6000, 6000, 6000}));
  EXPECT_EQ(readback->positions, (JointPositions{7500, 6000, 6000, 6000}));
  EXPECT_FALSE(writer->takeReadback().has_value());  // taken once
  peer->setPosition(0, 7000);  // a Maestro whose stored max for channel 0 is 7000
  writer->requestReadback();
  ASSERT_TRUE(writer->waitIdle());
  readback = writer->takeReadback();
  ASSERT_TRUE(readback.has_value());
  EXPECT_EQ(readback->positions[0], 7000);
}

}  // namespace
}  // namespace vergence::rig

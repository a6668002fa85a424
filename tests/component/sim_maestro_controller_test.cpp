// The simulated Maestro as a peer of the real one: raw protocol bytes in, real reply bytes
// out, its own channel limits, and the SimulatedServoController driving it through the codec,
// with Get Position reporting the pulse while the horn is still on its way.
#include <gtest/gtest.h>

#include "vergence/maestro/error_bits.hpp"
#include "vergence/maestro/protocol.hpp"
#include "vergence/sim/simulated_maestro.hpp"
#include "vergence/sim/simulated_servo_controller.hpp"

namespace vergence::sim {
namespace {

using maestro::Bytes;

ServosConfig fourJoints() {
  ServosConfig config;
  for (Joint joint : kAllJoints) config.joint(joint).channel = static_cast<int>(joint);
  return config;
}

TEST(SimMaestro, AnswersGetPositionWithThePulseNotTheHorn) {
  rig::SimulatedClock clock;
  SimulatedMaestro maestro(clock, std::vector<ServoPhysicsParams>(6));
  EXPECT_TRUE(maestro.receive(Bytes{0x84, 0x02, 0x70, 0x2E}).empty());  // channel 2 to 6000
  EXPECT_EQ(maestro.receive(Bytes{0x90, 0x02}), (Bytes{0x70, 0x17}));   // the pulse: 6000 at once
  clock.advance(0.01);
  EXPECT_DOUBLE_EQ(maestro.hornPosition(2), 6000);  // 16 qus take the horn 0.7 ms
  EXPECT_EQ(maestro.receive(Bytes{0x84, 0x02, 0x40, 0x3E}).size(), 0u);  // 8000
  clock.advance(0.05);
  EXPECT_EQ(maestro.receive(Bytes{0x90, 0x02}), (Bytes{0x40, 0x1F}));    // the pulse is there...
  EXPECT_NEAR(maestro.hornPosition(2), 6000 + 500 * 44.8 * 0.05, 1e-6);  // ...the horn is halfway
  EXPECT_EQ(maestro.pulsePosition(2), 8000);
  clock.advance(0.05);
  EXPECT_DOUBLE_EQ(maestro.hornPosition(2), 8000);  // 2000 qus in 0.089 s
}

TEST(SimMaestro, ClampsTargetsToItsStoredChannelLimits) {
  rig::SimulatedClock clock;
  std::vector<ServoPhysicsParams> channels(6);
  channels[1].min_qus = 4500;
  channels[1].max_qus = 7500;
  SimulatedMaestro maestro(clock, channels);
  maestro.receive(maestro::encodeSetTarget({}, 1, 8000));
  EXPECT_EQ(maestro.pulsePosition(1), 7500);
  maestro.receive(maestro::encodeSetTarget({}, 1, 4000));
  EXPECT_EQ(maestro.pulsePosition(1), 4500);
  maestro.receive(maestro::encodeSetTarget({}, 0, 9000));
  EXPECT_EQ(maestro.pulsePosition(0), 8000);  // the default 3968..8000 (992..2000 us)
  maestro.receive(maestro::encodeSetTarget({}, 0, 0));
  EXPECT_EQ(maestro.pulsePosition(0), 0);  // off is not clamped
}

TEST(SimMaestro, PololuProtocolForThisDeviceOnly) {
  rig::SimulatedClock clock;
  SimulatedMaestro maestro(clock, std::vector<ServoPhysicsParams>(6), 12);
  maestro.receive(Bytes{0xAA, 0x0C, 0x04, 0x02, 0x70, 0x2E});
  EXPECT_EQ(maestro.pulsePosition(2), 6000);
  maestro.receive(Bytes{0xAA, 0x0D, 0x04, 0x02, 0x40, 0x3E});  // device 13: not us
  EXPECT_EQ(maestro.pulsePosition(2), 6000);
  EXPECT_EQ(maestro.receive(Bytes{0xAA, 0x0C, 0x10, 0x02}), (Bytes{0x70, 0x17}));
  EXPECT_TRUE(maestro.receive(Bytes{0xAA, 0x0D, 0x10, 0x02}).empty());
}

TEST(SimMaestro, SplitPacketsAndSetMultipleTargets) {
  rig::SimulatedClock clock;
  SimulatedMaestro maestro(clock, std::vector<ServoPhysicsParams>(12));
  const Bytes command = maestro::encodeSetMultipleTargets({}, 3, std::vector<int>{6000, 7000});
  for (std::uint8_t byte : command) maestro.receive(std::span(&byte, 1));
  EXPECT_EQ(maestro.pulsePosition(3), 6000);
  EXPECT_EQ(maestro.pulsePosition(4), 7000);
}

TEST(SimMaestro, MicroMaestroRefusesSetMultipleTargets) {
  rig::SimulatedClock clock;
  SimulatedMaestro maestro(clock, std::vector<ServoPhysicsParams>(6));
  maestro.receive(maestro::encodeSetMultipleTargets({}, 0, std::vector<int>{7000, 7000}));
  EXPECT_EQ(maestro.pulsePosition(0), 5984);
  EXPECT_EQ(maestro.receive(Bytes{0xA1}), (Bytes{0x10, 0x00}));  // serial protocol error
}

TEST(SimMaestro, ProtocolErrorsAreReportedByGetErrorsAndThenCleared) {
  rig::SimulatedClock clock;
  SimulatedMaestro maestro(clock, std::vector<ServoPhysicsParams>(6));
  maestro.receive(Bytes{0x12, 0x84, 0x02});  // a stray data byte, then a command cut short
  maestro.receive(Bytes{0x90, 0x09});        // Get Position of a channel it does not have
  const Bytes reply = maestro.receive(Bytes{0xA1});
  ASSERT_EQ(reply.size(), 2u);
  EXPECT_TRUE(maestro::hasError(maestro::decodeErrors(reply[0], reply[1]),
                                maestro::ErrorBit::SerialProtocol));
  EXPECT_EQ(maestro.receive(Bytes{0xA1}), (Bytes{0x00, 0x00}));
}

TEST(SimMaestro, MovingStateFollowsTheSpeedLimitedPulse) {
  rig::SimulatedClock clock;
  SimulatedMaestro maestro(clock, std::vector<ServoPhysicsParams>(6));
  maestro.receive(maestro::encodeSetSpeed({}, 0, 20));  // 20 qus per 10 ms
  maestro.receive(maestro::encodeSetTarget({}, 0, 5984 + 200));
  EXPECT_EQ(maestro.receive(Bytes{0x93}), (Bytes{0x01}));
  clock.advance(0.0505);
  EXPECT_EQ(maestro.pulsePosition(0), 5984 + 100);
  clock.advance(0.05);
  EXPECT_EQ(maestro.receive(Bytes{0x93}), (Bytes{0x00}));
  EXPECT_EQ(maestro.pulsePosition(0), 5984 + 200);
}

TEST(SimMaestro, MiniSscAndGoHome) {
  rig::SimulatedClock clock;
  std::vector<ServoPhysicsParams> channels(6);
  channels[1].home_qus = 5000;
  SimulatedMaestro maestro(clock, channels);
  maestro.receive(maestro::encodeMiniSsc(1, 254));
  EXPECT_EQ(maestro.pulsePosition(1), 6000 + 1905);
  maestro.receive(Bytes{0xA2});
  EXPECT_EQ(maestro.pulsePosition(1), 5000);
  EXPECT_EQ(maestro.pulsePosition(0), 0);  // home "off"
}

TEST(SimServoController, ClampsLikeTheRealDriverAndReadsThePulseBack) {
  rig::SimulatedClock clock;
  ServosConfig config = fourJoints();
  config.joint(Joint::Left).max_qus = 7000;
  SimulatedServoController servos(config, clock);
  EXPECT_EQ(servos.lastTargets(),
            (rig::JointPositions{5984, 5984, 5984, 5984}));  // powers up at neutral
  EXPECT_TRUE(servos.setTargets({6500, 100, 9000, 0}));
  EXPECT_EQ(servos.lastTargets(), (rig::JointPositions{6500, 3968, 7000, 0}));
  EXPECT_EQ(servos.position(Joint::Pan), 6500);
  EXPECT_EQ(servos.position(Joint::Left), 7000);
  EXPECT_EQ(servos.position(Joint::Right), 0);
  EXPECT_LT(servos.maestro().hornPosition(0), 6500);  // no time has passed: the horn has not moved
  clock.advance(0.1);
  EXPECT_DOUBLE_EQ(servos.maestro().hornPosition(0), 6500 - 8);  // the default 16 qus deadband
  EXPECT_DOUBLE_EQ(servos.maestro().hornPosition(3), 5984);      // limp where it was
  EXPECT_EQ(servos.status().device, "sim");
  EXPECT_TRUE(servos.status().connected);
  EXPECT_FALSE(servos.status().dry_run);
}

TEST(SimServoController, SpeedLimitsFromTheConfigReachTheSimulatedMaestro) {
  rig::SimulatedClock clock;
  ServosConfig config = fourJoints();
  config.joint(Joint::Tilt).speed_deg_s = 100;  // 45 qus per 10 ms
  SimulatedServoController servos(config, clock);
  servos.setTargets({5984, 5984 + 900, 5984, 5984});
  EXPECT_EQ(servos.moving(), true);
  clock.advance(0.1005);
  EXPECT_EQ(servos.position(Joint::Tilt), 5984 + 450);
  clock.advance(0.2);
  EXPECT_EQ(servos.moving(), false);
  EXPECT_EQ(servos.position(Joint::Tilt), 5984 + 900);
}

TEST(SimServoController, PhysicsFromTheJointsAndDryRun) {
  rig::SimulatedClock clock;
  ServosConfig config = fourJoints();
  config.joint(Joint::Right).channel = 5;
  config.joint(Joint::Right).deadband_qus = 16;
  config.joint(Joint::Right).servo_speed_deg_s = 250;
  const auto params = SimulatedServoController::channelParams(config);
  ASSERT_EQ(params.size(), 6u);
  EXPECT_EQ(params[5].deadband_qus, 16);
  EXPECT_EQ(params[5].slew_deg_s, 250);
  SimulatedServoController servos(config, clock, {}, true);
  EXPECT_TRUE(servos.status().dry_run);
  servos.setTargets({5984, 5984, 5984, 5984 + 6});  // inside the deadband
  clock.advance(1);
  EXPECT_DOUBLE_EQ(servos.maestro().hornPosition(5), 5984);
  EXPECT_EQ(servos.readErrors(), 0);
  EXPECT_TRUE(servos.relax());
  EXPECT_EQ(servos.position(Joint::Pan), 0);
}

TEST(SimServoController, ReadErrorsDecodesTheSimulatedMaestrosBits) {
  rig::SimulatedClock clock;
  SimulatedServoController servos(fourJoints(), clock);
  servos.maestro().receive(Bytes{0x12});  // a stray byte on the line
  EXPECT_EQ(servos.readErrors(), maestro::errorMask(maestro::ErrorBit::SerialProtocol));
  EXPECT_EQ(servos.status().errors_description, "the Maestro reports: serial_protocol");
  EXPECT_EQ(servos.status().errors, std::vector<std::string>{"serial_protocol"});
  EXPECT_EQ(servos.readErrors(), 0);  // read, and so cleared
  EXPECT_EQ(servos.status().error_bits, 0);
  EXPECT_TRUE(servos.status().errors_description.empty());
  EXPECT_EQ(servos.status().errors_seen_bits, maestro::errorMask(maestro::ErrorBit::SerialProtocol));
}

}  // namespace
}  // namespace vergence::sim

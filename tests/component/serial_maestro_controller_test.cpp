// MaestroServoController against a pty peer: the exact bytes of every command (limits at open,
// clamped targets per model and protocol), the replies decoded, a silent device, and a hangup
// followed by a reconnect through the same path (a symlink moved to a new pty).
#include <gtest/gtest.h>

#include "component/serial_pty_peer.hpp"
#include "vergence/maestro/error_bits.hpp"
#include "vergence/maestro/maestro_servo_controller.hpp"

namespace vergence::maestro {
namespace {

using testing::PtyPeer;
using testing::TempDir;

class MaestroControllerTest : public ::testing::Test {
 protected:
  MaestroControllerTest() : link(dir.path() / "ttyMaestro"), peer(std::make_unique<PtyPeer>(link)) {
    for (Joint joint : kAllJoints) config.joint(joint).channel = static_cast<int>(joint);
    config.device = link.string();
    config.read_timeout_ms = 2000;
    config.joint(Joint::Tilt).speed_deg_s = 100;    // 45 units
    config.joint(Joint::Tilt).accel_deg_s2 = 1000;  // 36 units
  }
  // Set Speed and Set Acceleration for channels 0..3, tilt limited.
  static Bytes limits() {
    return {0x87, 0, 0, 0, 0x89, 0, 0, 0, 0x87, 1, 45, 0, 0x89, 1, 36, 0,
            0x87, 2, 0, 0, 0x89, 2, 0, 0, 0x87, 3, 0,  0, 0x89, 3, 0,  0};
  }

  TempDir dir;
  std::filesystem::path link;
  std::unique_ptr<PtyPeer> peer;
  ServosConfig config;
  rig::SimulatedClock clock;
};

TEST_F(MaestroControllerTest, SendsLimitsAtOpenThenClampedTargetsOnePerServo) {
  MaestroServoController servos(config, clock);
  EXPECT_EQ(peer->take(limits().size()), limits());
  EXPECT_TRUE(servos.status().connected);
  EXPECT_EQ(servos.status().device, link.string());

  EXPECT_TRUE(servos.setTargets({6000, 9000, 100, 0}));  // above max, below min, off
  EXPECT_EQ(peer->take(16),
            (Bytes{0x84, 0, 0x70, 0x2E, 0x84, 1, 0x40, 0x3E, 0x84, 2, 0x00, 0x1F, 0x84, 3, 0, 0}));
  EXPECT_EQ(servos.lastTargets(), (rig::JointPositions{6000, 8000, 3968, 0}));
}

TEST_F(MaestroControllerTest, MiniMaestroInPololuProtocolUsesSetMultipleTargets) {
  config.model = MaestroModel::Mini12;
  config.protocol = MaestroProtocol::Pololu;
  config.device_number = 12;
  MaestroServoController servos(config, clock);
  peer->take(4 * 2 * 6);  // the limits, six bytes each in the Pololu protocol
  servos.setTargets({6000, 6000, 6000, 6000});
  EXPECT_EQ(peer->take(13),
            (Bytes{0xAA, 12, 0x1F, 4, 0, 0x70, 0x2E, 0x70, 0x2E, 0x70, 0x2E, 0x70, 0x2E}));
}

TEST_F(MaestroControllerTest, DecodesPositionMovingAndErrors) {
  MaestroServoController servos(config, clock);
  peer->take(limits().size());
  peer->setPosition(2, 6000);
  EXPECT_EQ(servos.position(Joint::Left), 6000);  // 0x70 0x17, not the seed's 3056
  EXPECT_EQ(peer->take(2), (Bytes{0x90, 0x02}));
  peer->setPosition(3, 3968);  // 0x80 0x0F: a low byte with its top bit set
  EXPECT_EQ(servos.position(Joint::Right), 3968);
  peer->setMoving(true);
  EXPECT_EQ(servos.moving(), true);
  peer->setMoving(false);
  EXPECT_EQ(servos.moving(), false);
  peer->setErrors(errorMask(ErrorBit::SerialProtocol) | errorMask(ErrorBit::ScriptStack));
  const auto bits = servos.readErrors();
  ASSERT_TRUE(bits.has_value());
  EXPECT_EQ(errorNames(*bits), (std::vector<std::string>{"serial_protocol", "script_stack"}));
  EXPECT_EQ(servos.status().error_bits, *bits);
  EXPECT_EQ(servos.status().errors_description, "the Maestro reports: serial_protocol, script_stack");
  EXPECT_TRUE(servos.status().error.empty()) << servos.status().error;  // an I/O error is another thing
}

TEST_F(MaestroControllerTest, SilentDeviceIsAnErrorNotAHang) {
  config.read_timeout_ms = 50;
  MaestroServoController servos(config, clock);
  peer->take(limits().size());
  peer->setSilent(true);
  EXPECT_FALSE(servos.position(Joint::Pan).has_value());
  EXPECT_FALSE(servos.moving().has_value());
  const auto status = servos.status();
  EXPECT_TRUE(status.connected);  // there, just not answering
  EXPECT_NE(status.error.find("did not answer"), std::string::npos) << status.error;
  peer->setSilent(false);
  peer->setPosition(0, 5000);
  EXPECT_EQ(servos.position(Joint::Pan), 5000);
  EXPECT_TRUE(servos.status().error.empty());
}

TEST_F(MaestroControllerTest, HangupThenReconnectThroughTheSamePathResendsEverything) {
  MaestroServoController servos(config, clock, ReconnectPolicy{1.0, 8.0});
  peer->take(limits().size());
  servos.setTargets({6000, 6000, 6000, 6000});
  peer->take(16);

  peer->hangUp();  // unplugged
  EXPECT_FALSE(servos.setTargets({7000, 6000, 6000, 6000}));
  auto status = servos.status();
  EXPECT_FALSE(status.connected);
  EXPECT_NE(status.error.find("vanished"), std::string::npos) << status.error;
  EXPECT_EQ(servos.lastTargets()[0], 7000);  // remembered for when it is back

  peer = std::make_unique<PtyPeer>(link);  // plugged in again, the link moved to the new pty
  EXPECT_FALSE(servos.setTargets({7100, 6000, 6000, 6000}));  // inside the backoff: no attempt
  EXPECT_TRUE(peer->received().empty());
  clock.advance(1.5);
  EXPECT_TRUE(servos.setTargets({7200, 6000, 6000, 6000}));
  // The limits again, then the latest targets once (7200 = 0x20 0x38); nothing stale.
  Bytes expected = limits();
  const Bytes latest{0x84, 0, 0x20, 0x38, 0x84, 1, 0x70, 0x2E,
                     0x84, 2, 0x70, 0x2E, 0x84, 3, 0x70, 0x2E};
  expected.insert(expected.end(), latest.begin(), latest.end());
  EXPECT_EQ(peer->take(expected.size()), expected);
  servos.position(Joint::Pan);  // a round trip: nothing else was queued behind those
  EXPECT_EQ(peer->received(), (Bytes{0x90, 0}));
  status = servos.status();
  EXPECT_TRUE(status.connected);
  EXPECT_TRUE(status.error.empty()) << status.error;
  EXPECT_EQ(status.reconnects, 1u);
}

TEST_F(MaestroControllerTest, StartsWithoutTheDeviceAndBacksOff) {
  peer->hangUp();
  std::filesystem::remove(link);
  MaestroServoController servos(config, clock, ReconnectPolicy{1.0, 4.0});
  auto status = servos.status();
  EXPECT_FALSE(status.connected);
  EXPECT_NE(status.error.find("does not exist"), std::string::npos) << status.error;
  EXPECT_FALSE(servos.setTargets({6000, 6000, 6000, 6000}));
  clock.advance(1.1);
  EXPECT_FALSE(servos.setTargets({6000, 6000, 6000, 6000}));  // tried, failed: next in 2 s
  peer = std::make_unique<PtyPeer>(link);
  clock.advance(1.5);
  EXPECT_FALSE(servos.setTargets({6000, 6000, 6000, 6000}));  // 1.5 s < the doubled backoff
  clock.advance(1.0);
  EXPECT_TRUE(servos.setTargets({6000, 6000, 6000, 6000}));
  EXPECT_EQ(servos.status().reconnects, 0u);  // a first connection is not a reconnection
  EXPECT_EQ(peer->take(limits().size() + 16).size(),
            limits().size() + 16);  // limits, then the targets
  servos.position(Joint::Pan);
  EXPECT_EQ(peer->received(), (Bytes{0x90, 0}));
}

TEST_F(MaestroControllerTest, OnExitOffRelaxesEveryChannel) {
  config.on_exit = OnExit::Off;
  MaestroServoController servos(config, clock);
  peer->take(limits().size());
  servos.setTargets({6000, 6000, 6000, 6000});
  peer->take(16);
  servos.applyOnExit();
  EXPECT_EQ(peer->take(16), (Bytes{0x84, 0, 0, 0, 0x84, 1, 0, 0, 0x84, 2, 0, 0, 0x84, 3, 0, 0}));
}

TEST_F(MaestroControllerTest, OnExitNeutralGoesToNeutralWaitsThenRelaxes) {
  config.on_exit = OnExit::Neutral;
  MaestroServoController servos(config, clock);
  peer->take(limits().size());
  servos.applyOnExit();
  const Bytes sent = peer->waitForBytes(16 + 8 + 16);
  // neutral 5984 = 0x60 0x2E on every channel, then Get Position on each, then off
  const Bytes neutral{0x84, 0, 0x60, 0x2E, 0x84, 1, 0x60, 0x2E,
                      0x84, 2, 0x60, 0x2E, 0x84, 3, 0x60, 0x2E};
  ASSERT_GE(sent.size(), 40u);
  EXPECT_EQ(Bytes(sent.begin(), sent.begin() + 16), neutral);
  EXPECT_EQ(Bytes(sent.begin() + 16, sent.begin() + 24),
            (Bytes{0x90, 0, 0x90, 1, 0x90, 2, 0x90, 3}));
  EXPECT_EQ(Bytes(sent.end() - 16, sent.end()),
            (Bytes{0x84, 0, 0, 0, 0x84, 1, 0, 0, 0x84, 2, 0, 0, 0x84, 3, 0, 0}));
}

TEST_F(MaestroControllerTest, OnExitHoldSendsNothing) {
  config.on_exit = OnExit::Hold;
  MaestroServoController servos(config, clock);
  peer->take(limits().size());
  servos.applyOnExit();
  servos.position(Joint::Pan);  // a round trip, so anything sent before it has arrived
  EXPECT_EQ(peer->received(), (Bytes{0x90, 0}));
}

}  // namespace
}  // namespace vergence::maestro

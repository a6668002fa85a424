// The loop on a simulated head reached through the real termios driver on a pty: a Maestro
// whose stored limits are narrower than the configuration (found, named, and the depth taken
// from the pulse really sent), Get Errors in the status, the watchdog holding a ramping head
// while the loop hangs and letting go when it is back, and a failing component that makes the
// loop stop the head the configured way and start again.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "component/faulty_rigs.hpp"
#include "loop_test_support.hpp"
#include "vergence/geometry/joint_mapping.hpp"
#include "vergence/maestro/error_bits.hpp"

namespace vergence::loop {
namespace {

using vergence::testing::PtyMaestroRig;
using vergence::testing::TargetLog;

// Bounded polling for what the loop's or the writer's thread does.
bool eventually(const std::function<bool()>& condition, int attempts = 2000) {
  for (int i = 0; i < attempts; ++i) {
    if (condition()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return condition();
}

// Steps the stepped head, letting the writer finish each frame's work first, until `done`.
bool stepUntil(ControlLoop& loop, PtyMaestroRig& rig, const std::function<bool()>& done,
               int frames = 300) {
  for (int i = 0; i < frames; ++i) {
    if (done()) return true;
    loop.step(1.0);
    rig.writer().waitIdle();
  }
  return done();
}

TEST(LoopServoFaults, AStoredLimitNarrowerThanTheConfigIsFoundAndDepthUsesThePulseReallySent) {
  Config config = testing::steppedConfig(100, "geometric");
  // The left eye's channel keeps 5700..8000 in the Maestro's own settings: it cannot turn
  // inward past 6.3 deg, while the face at 250 mm needs 11.3 deg.
  config.sim.maestro_limits[static_cast<int>(Joint::Left)] = {5700, 8000};
  config.sim.target.position_mm = {0, 0, 250};
  PtyMaestroRig rig(config);
  ControlLoop loop(config, rig, nullptr);
  ASSERT_TRUE(stepUntil(loop, rig, [&] { return !loop.status().stored_limits.empty(); }));
  // A few more frames to read depth with the real angles.
  for (int i = 0; i < 20; ++i) {
    loop.step(1.0);
    rig.writer().waitIdle();
  }
  const LoopStatus s = loop.status();
  ASSERT_EQ(s.stored_limits.size(), 1u);
  const StoredLimit& limit = s.stored_limits[0];
  EXPECT_EQ(limit.joint, Joint::Left);
  EXPECT_EQ(limit.channel, 2);
  EXPECT_FALSE(limit.upper);  // its minimum
  EXPECT_EQ(limit.limit_qus, 5700);
  EXPECT_EQ(limit.configured_qus, 3968);
  EXPECT_LT(limit.commanded_qus, 5700);
  // The loop took the pulse the Maestro really sends as the left eye's position and angle.
  const JointStatus& left = s.servos[static_cast<int>(Joint::Left)];
  EXPECT_EQ(left.position_qus, 5700);
  EXPECT_NEAR(left.angle_deg, geometry::positionToAngle(config.servos.joint(Joint::Left), 5700),
              1e-9);
  EXPECT_TRUE(left.at_limit);
  // Depth from the real angles and the residual disparity, not from the commanded ones.
  ASSERT_TRUE(s.depth_mm.has_value());
  const double truth = rig.sim().simulationState().true_depth_mm;
  EXPECT_NEAR(*s.depth_mm, truth, 0.02 * truth);
  const nlohmann::json j = toJson(s);
  EXPECT_EQ(j["servo_controller"]["stored_limits"][0]["joint"], "left");
  EXPECT_EQ(j["servo_controller"]["stored_limits"][0]["side"], "min");
  EXPECT_EQ(j["servo_controller"]["stored_limits"][0]["limit_qus"], 5700);
}

// Small frames where nothing needs a face found: the tests are about the servos.
Config smallFrames(Config config) {
  config.cameras.width = 160;
  config.cameras.height = 120;
  return config;
}

TEST(LoopServoFaults, TheMaestrosErrorBitsReachTheStatusNamed) {
  Config config = smallFrames(testing::steppedConfig(100, "manual"));
  PtyMaestroRig rig(config);
  ControlLoop loop(config, rig, nullptr);
  const auto bits = maestro::errorMask(maestro::ErrorBit::SerialOverrun);
  rig.maestro().raiseErrors(bits);
  ASSERT_TRUE(stepUntil(
      loop, rig, [&] { return loop.status().servo_controller.error_bits == bits; }, 120));
  const nlohmann::json j = toJson(loop.status());
  EXPECT_EQ(j["servo_controller"]["errors"], nlohmann::json::array({"serial_overrun"}));
  EXPECT_EQ(j["servo_controller"]["errors_description"], "the Maestro reports: serial_overrun");
  // Read once, the bits are cleared on the device: the next poll (a second on) reports none.
  ASSERT_TRUE(stepUntil(
      loop, rig, [&] { return loop.status().servo_controller.error_bits == 0; }, 120));
  EXPECT_EQ(loop.status().servo_controller.errors_seen_bits, bits);
}

TEST(LoopServoFaults, TheWatchdogHoldsARampingHeadWhileTheLoopHangsAndTheLoopTakesOverAgain) {
  Config config = smallFrames(testing::steppedConfig(100, "manual"));
  JointConfig& pan = config.servos.joint(Joint::Pan);
  pan.speed_deg_s = 20;  // the Maestro ramps the pan pulse: 30 deg take 1.5 s
  rig::ServoWriterOptions writer;
  writer.watchdog_s = rig::ServoWriter::watchdogLimitS(config.cameras.fps);
  ASSERT_DOUBLE_EQ(writer.watchdog_s, 0.5);
  PtyMaestroRig rig(config, writer);
  ControlLoop loop(config, rig, nullptr);
  // A failed assertion below must not leave the loop blocked in the camera while it is
  // joined: the camera is released before the loop goes.
  struct ReleaseCamera {
    vergence::testing::FaultyCameras& cameras;
    ~ReleaseCamera() { cameras.release(); }
  } release_camera{rig.faults()};
  loop.start();
  ASSERT_TRUE(eventually([&] { return loop.status().frame >= 5; }));
  const int from = loop.status().servos[0].position_qus;
  ASSERT_TRUE(loop.jog(Joint::Pan, 30).isOk());
  const int goal = from + static_cast<int>(std::lround(30 * pan.qus_per_degree));
  rig.faults().blockAfter(3);  // a few frames into the ramp the camera hangs
  ASSERT_TRUE(rig.faults().waitBlocked());
  // The writer thread and the pty carry the target; on a loaded machine it may still be on its way.
  ASSERT_TRUE(eventually([&] { return rig.maestro().target(0) == goal; }))
      << rig.maestro().target(0);
  EXPECT_FALSE(loop.status().servo_controller.watchdog_tripped);

  rig.simulatedClock().advance(0.6);  // the loop has been silent for more than 0.5 s
  ASSERT_TRUE(eventually([&] { return rig.maestro().target(0) != goal; }))
      << "nothing held the head";
  const int held = rig.maestro().target(0);
  EXPECT_GT(held, from);
  EXPECT_LT(held, goal);
  LoopStatus s = loop.status();
  EXPECT_TRUE(s.servo_controller.watchdog_tripped);
  EXPECT_EQ(s.servo_controller.watchdog_trips, 1u);
  EXPECT_TRUE(toJson(s)["watchdog"]["tripped"].get<bool>());
  rig.simulatedClock().advance(2.0);  // long past the end of the ramp it would have made
  EXPECT_EQ(rig.maestro().pulsePosition(0), held);

  rig.faults().release();  // the camera is back: the loop resumes
  ASSERT_TRUE(eventually([&] {
    const LoopStatus now = loop.status();
    return !now.servo_controller.watchdog_tripped && now.servos[0].position_qus == held;
  })) << "the loop did not take over the held position";
  ASSERT_TRUE(loop.jog(Joint::Pan, -1).isOk());  // jogs start from where the head really is
  const int expected = held - static_cast<int>(std::lround(pan.qus_per_degree));
  ASSERT_TRUE(eventually([&] { return rig.maestro().target(0) == expected; }));
  loop.stop();
}

TEST(LoopServoFaults, AThrowingComponentStopsTheHeadTheConfiguredWayAndTheLoopStartsAgain) {
  Config config = smallFrames(testing::steppedConfig(100, "geometric"));
  config.servos.on_exit = OnExit::Off;
  PtyMaestroRig rig(config);
  TargetLog log(rig.maestro());
  LoopOptions options;
  options.restart = {0.05, 0.1, 30};
  ControlLoop loop(config, rig, nullptr, options);
  loop.start();
  ASSERT_TRUE(eventually([&] { return loop.status().frame >= 5; }));
  rig.faults().throwAfter(0, "the camera exploded");
  ASSERT_TRUE(eventually([&] { return loop.status().loop_failures == 1; }));
  const std::uint64_t calls = rig.faults().calls();
  // Started again: frames flow once more.
  ASSERT_TRUE(
      eventually([&] { return !loop.status().restarting && rig.faults().calls() > calls + 5; }));
  loop.stop();
  const LoopStatus s = loop.status();
  EXPECT_EQ(s.loop_failures, 1u);
  EXPECT_NE(s.last_loop_failure.find("the camera exploded"), std::string::npos)
      << s.last_loop_failure;
  EXPECT_NE(s.last_loop_failure.find("control loop"), std::string::npos) << s.last_loop_failure;

  // On the Maestro's side: pulses off on every joint (on_exit off), then neutral again.
  const auto targets = log.targets();
  std::size_t off = targets.size();
  for (std::size_t i = 0; i + 4 <= targets.size(); ++i) {
    bool all_off = true;
    for (std::size_t k = 0; k < 4; ++k) all_off = all_off && targets[i + k].value_qus == 0;
    if (all_off) {
      off = i;
      break;
    }
  }
  ASSERT_LT(off, targets.size()) << "on_exit off did not turn the pulses off";
  ASSERT_GE(targets.size(), off + 8) << "nothing was sent after the restart";
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(targets[off + k].channel, static_cast<int>(k));
    EXPECT_EQ(targets[off + 4 + k].value_qus, 5984) << "the restart did not start from neutral";
  }
}

TEST(LoopServoFaults, OnExitNeutralAfterAFailureGoesToNeutralThenOff) {
  Config config = smallFrames(testing::steppedConfig(100, "manual"));
  config.servos.on_exit = OnExit::Neutral;
  PtyMaestroRig rig(config);
  LoopOptions options;
  options.restart = {5.0, 5.0, 30};  // no restart within this test
  ControlLoop loop(config, rig, nullptr, options);
  loop.start();
  ASSERT_TRUE(loop.jog(Joint::Pan, 10).isOk());
  ASSERT_TRUE(eventually([&] { return rig.maestro().target(0) != 5984; }));
  TargetLog log(rig.maestro());
  rig.faults().throwAfter(0, "broken");
  ASSERT_TRUE(eventually([&] { return loop.status().restarting; }));
  ASSERT_TRUE(eventually([&] { return log.targets().size() >= 8; }));
  loop.stop();
  const auto targets = log.targets();
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(targets[k].value_qus, 5984) << k;
    EXPECT_EQ(targets[4 + k].value_qus, 0) << k;
  }
}

}  // namespace
}  // namespace vergence::loop

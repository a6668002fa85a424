// The loop's commands and status as the API sees them: what each mode allows, bad input,
// recenter in every mode, jog and look in manual mode, and the /api/status document.
#include <algorithm>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <thread>

#include <nlohmann/json.hpp>

#include "loop_test_support.hpp"
#include "vergence/experiment/fixation.hpp"
#include "vergence/rig/camera_timing.hpp"
#include "vergence/sim/error_profile.hpp"

namespace vergence::loop {
namespace {

using experiment::FixationResult;
using experiment::fixateOn;

using testing::SimLoop;
using testing::steppedConfig;

void stepFrames(ControlLoop& loop, int n) {
  for (int i = 0; i < n; ++i) loop.step(1.0);
}

TEST(LoopCommands, JogAndLookAreForManualModeOnly) {
  SimLoop sim(steppedConfig(100, "geometric"));
  EXPECT_EQ(sim.loop.jog(Joint::Pan, 5).code, CommandResult::Code::Conflict);
  EXPECT_EQ(sim.loop.lookAt({0, 0, 500}).code, CommandResult::Code::Conflict);
  EXPECT_EQ(sim.loop.lookAtPixel(geometry::Eye::Left, {100, 100}, 500.0).code,
            CommandResult::Code::Conflict);
  ASSERT_TRUE(sim.loop.setMode("manual").isOk());
  EXPECT_EQ(sim.loop.status().mode, "manual");  // at once, before the loop applies it
  EXPECT_TRUE(sim.loop.jog(Joint::Pan, 5).isOk());
  stepFrames(sim.loop, 2);
  const LoopStatus s = sim.loop.status();
  EXPECT_NEAR(s.servos[0].angle_deg, 5, 0.05);
  EXPECT_EQ(s.servos[0].position_qus, 5984 + static_cast<int>(std::lround(5 * 44.8)));
}

TEST(LoopCommands, BadInputIsABadRequest) {
  SimLoop sim(steppedConfig(100, "manual"));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(sim.loop.jog(Joint::Left, nan).code, CommandResult::Code::BadRequest);
  EXPECT_EQ(sim.loop.jog(Joint::Left, inf).code, CommandResult::Code::BadRequest);
  EXPECT_EQ(sim.loop.lookAt({0, nan, 500}).code, CommandResult::Code::BadRequest);
  EXPECT_EQ(sim.loop.lookAt({0, 0, -5}).code, CommandResult::Code::BadRequest);
  EXPECT_EQ(sim.loop.lookAtPixel(geometry::Eye::Left, {5000, 10}, std::nullopt).code,
            CommandResult::Code::BadRequest);
  const CommandResult mode = sim.loop.setMode("psychic");
  EXPECT_EQ(mode.code, CommandResult::Code::BadRequest);
  for (const std::string& valid : ControlLoop::modes()) {
    EXPECT_NE(mode.detail.find(valid), std::string::npos) << mode.detail;
  }
  EXPECT_EQ(sim.loop.status().mode, "manual");
}

TEST(LoopCommands, JogIsClampedAndFlaggedAtTheLimit) {
  SimLoop sim(steppedConfig(100, "manual"));
  ASSERT_TRUE(sim.loop.jog(Joint::Tilt, 200).isOk());
  stepFrames(sim.loop, 2);
  const LoopStatus s = sim.loop.status();
  const JointConfig& tilt = sim.config.servos.joint(Joint::Tilt);
  EXPECT_GE(s.servos[1].position_qus, tilt.min_qus);
  EXPECT_LE(s.servos[1].position_qus, tilt.max_qus);
  EXPECT_TRUE(s.servos[1].at_limit);
}

// An eye that must arrive from below goes to a via first and returns from there; a jog of
// another joint sent before it returns (a calibration's pan step sends three in a row) must
// neither drop that return nor send it early. Either way the horn rests a deadband from where
// the target says, arrived from above: the fit then read a neck step 0.36 deg short.
TEST(LoopCommands, AJogOfAnotherJointKeepsAnEyesReturnFromBelow) {
  Config config = steppedConfig(100, "manual");
  config.sim.profile = "seed-like";  // its horns have the configured deadband (16 qus)
  SimLoop sim(config);
  const JointConfig& left = config.servos.joint(Joint::Left);
  stepFrames(sim.loop, 2);
  // The left eye's direction is -1: an inward turn lowers its pulse, so it comes from below.
  ASSERT_TRUE(sim.loop.jog(Joint::Left, 8).isOk());
  ASSERT_TRUE(sim.loop.jog(Joint::Right, -3).isOk());
  ASSERT_TRUE(sim.loop.jog(Joint::Pan, 2).isOk());
  stepFrames(sim.loop, 30);
  const LoopStatus s = sim.loop.status();
  const int wanted = left.neutral_qus - static_cast<int>(std::lround(8 * left.qus_per_degree));
  EXPECT_EQ(s.servos[static_cast<int>(Joint::Left)].position_qus, wanted);
  // Arrived from below: the horn rests half its own deadband (not the configured one) under
  // the pulse.
  const sim::ErrorProfile profile = sim::ErrorProfile::fromConfig(config);
  const double half = profile.deadband_qus[static_cast<int>(Joint::Left)] / 2;
  EXPECT_NEAR(sim.rig->simulationState().physical.left_deg,
              profile.physicalAngle(left, Joint::Left, wanted - half), 1e-6);

  // And a second jog of the same eye while its return is pending starts from where it is going.
  ASSERT_TRUE(sim.loop.jog(Joint::Left, 4).isOk());
  ASSERT_TRUE(sim.loop.jog(Joint::Left, 1).isOk());
  stepFrames(sim.loop, 30);
  EXPECT_EQ(sim.loop.status().servos[static_cast<int>(Joint::Left)].position_qus,
            left.neutral_qus - static_cast<int>(std::lround(13 * left.qus_per_degree)));
}

// A frame stamped only on arrival may have been exposed up to its timing uncertainty
// earlier: it shows the head at rest only once even that earliest exposure is after the horns
// arrived. Taken at its stamp, a frame from before a small tilt step looks as still as one
// from after it, and a head 150 ms late behind its stamps hunted its tilt for 25 s.
TEST(LoopCommands, AFrameOfUncertainTimingIsStillOnlyOnceItsEarliestExposureIs) {
  const auto framesSkippedAfterASmallTiltStep = [](bool stamp_exposure) {
    Config config = steppedConfig(100, "manual");
    config.sim.latency_ms = 150;
    config.sim.stamp_exposure = stamp_exposure;
    SimLoop sim(config);
    stepFrames(sim.loop, 5);
    const std::uint64_t before = sim.loop.status().frames_skipped_settling;
    EXPECT_TRUE(sim.loop.jog(Joint::Tilt, 0.4).isOk());  // 18 qus: a tenth of a degree's travel
    stepFrames(sim.loop, 30);
    return sim.loop.status().frames_skipped_settling - before;
  };
  // The simulator's own exposure stamps: the settle model alone decides (the frames exposed
  // during the move, delivered 150 ms later: 6 here).
  EXPECT_LE(framesSkippedAfterASmallTiltStep(true), 8u);
  // Arrival stamps, latency unknown (0.35 s either way): at 30 fps ten frames and more.
  EXPECT_GE(framesSkippedAfterASmallTiltStep(false),
            static_cast<std::uint64_t>(std::floor(rig::kUnknownArrivalLatencyUncertaintyS * 30)));
}

// The status's latency is exposure to command, the camera's own delay included; its
// command_latency_ms is the server's part alone, from the later eye's arrival. On the stepped
// clock the server takes no time, so all of a 120 ms camera's delay is the camera's.
TEST(LoopCommands, TheStatusKeepsTheCamerasDelayApartFromTheServers) {
  Config config = steppedConfig(100, "geometric");
  config.sim.latency_ms = 120;
  SimLoop sim(config);
  stepFrames(sim.loop, 20);
  const LoopStatus status = sim.loop.status();
  ASSERT_GT(status.frames_processed, 0u);
  EXPECT_NEAR(status.latency_ms, 120, 1000.0 / config.cameras.fps);
  EXPECT_GE(status.latency_ms, 120 - 1e-6);
  EXPECT_NEAR(status.command_latency_ms, 0, 1e-6);
  EXPECT_DOUBLE_EQ(toJson(status)["command_latency_ms"].get<double>(), status.command_latency_ms);
}

TEST(LoopCommands, RecenterWorksInEveryModeAndTheControllerStartsAgain) {
  SimLoop sim(steppedConfig(100, "geometric"));
  ASSERT_TRUE(fixateOn(sim.loop, *sim.rig, {150, 0, 400}).converged);
  EXPECT_NE(sim.loop.status().servos[0].position_qus, 5984);
  ASSERT_TRUE(sim.loop.recenter().isOk());
  // An eye moving down goes below neutral first and comes up to it once that move has settled;
  // every joint stands at neutral before the controller moves again.
  bool all_neutral = false;
  for (int frame = 0; frame < 15 && !all_neutral; ++frame) {
    sim.loop.step(1.0);
    const LoopStatus now = sim.loop.status();
    all_neutral = std::all_of(kAllJoints.begin(), kAllJoints.end(), [&](Joint j) {
      return now.servos[static_cast<int>(j)].position_qus == sim.config.servos.joint(j).neutral_qus;
    });
  }
  EXPECT_TRUE(all_neutral);
  LoopStatus s = sim.loop.status();
  // From neutral the geometric controller fixates the face again.
  const FixationResult again = fixateOn(sim.loop, *sim.rig, {150, 0, 400});
  EXPECT_TRUE(again.converged);
  ASSERT_TRUE(sim.loop.setMode("manual").isOk());
  ASSERT_TRUE(sim.loop.recenter().isOk());
  stepFrames(sim.loop, 2);
  s = sim.loop.status();
  EXPECT_EQ(s.servos[0].position_qus, sim.config.servos.joint(Joint::Pan).neutral_qus);
}

TEST(LoopCommands, LookAtInManualModeFixatesThePoint) {
  SimLoop sim(steppedConfig(100, "manual"));
  ASSERT_TRUE(sim.loop.lookAt({0, 0, 500}).isOk());
  stepFrames(sim.loop, 2);
  const LoopStatus s = sim.loop.status();
  const double vergence = std::atan2(50, 500) * 180 / M_PI;
  EXPECT_NEAR(s.servos[2].angle_deg, vergence, 0.03);
  EXPECT_NEAR(s.servos[3].angle_deg, vergence, 0.03);
}

TEST(LoopCommands, FixateOnCommandIsOneFixationThenHold) {
  Config config = steppedConfig(100, "geometric");
  config.control.geometric_trigger = GeometricTrigger::OnCommand;
  SimLoop sim(config);
  sim.rig->placeTarget({0, 0, 450});
  stepFrames(sim.loop, 5);
  EXPECT_EQ(sim.loop.status().fixations, 0u);
  ASSERT_TRUE(sim.loop.fixate().isOk());
  stepFrames(sim.loop, 10);
  const LoopStatus s = sim.loop.status();
  EXPECT_EQ(s.fixations, 1u);
  // One fixation (an eye moving down arrives from below: two moves), then it holds.
  EXPECT_LE(s.servos[2].moves, 2u);
  EXPECT_LE(s.servos[3].moves, 2u);
  stepFrames(sim.loop, 10);
  EXPECT_EQ(sim.loop.status().servos[2].moves, s.servos[2].moves);
  EXPECT_EQ(sim.loop.status().servos[3].moves, s.servos[3].moves);
  EXPECT_EQ(sim.loop.status().fixations, 1u);
  ASSERT_TRUE(sim.loop.setMode("manual").isOk());
  EXPECT_EQ(sim.loop.fixate().code, CommandResult::Code::Conflict);
}

TEST(LoopCommands, StatusDocumentHasTheContractsFields) {
  SimLoop sim(steppedConfig(100, "geometric"));
  nlohmann::json before = toJson(sim.loop.status());
  EXPECT_TRUE(before["depth_mm"].is_null());
  EXPECT_TRUE(before["fixation_mm"].is_null());
  ASSERT_TRUE(fixateOn(sim.loop, *sim.rig, {0, 0, 600}).converged);
  const nlohmann::json j = toJson(sim.loop.status());
  EXPECT_EQ(j["mode"], "geometric");
  EXPECT_TRUE(j["converged"].get<bool>());
  EXPECT_GT(j["frame"].get<int>(), 0);
  EXPECT_GT(j["loop_hz"].get<double>(), 20);
  EXPECT_NEAR(j["depth_mm"].get<double>(), 600, 10);
  EXPECT_NEAR(j["fixation_mm"]["z"].get<double>(), 600, 10);
  for (const char* joint : {"pan", "tilt", "left", "right"}) {
    EXPECT_TRUE(j["servos"][joint]["position_qus"].is_number_integer()) << joint;
    EXPECT_TRUE(j["servos"][joint]["angle_deg"].is_number()) << joint;
  }
  for (const char* eye : {"left", "right"}) {
    for (const char* key : {"x", "y", "w", "h"}) EXPECT_TRUE(j["faces"][eye][key].is_number());
  }
  EXPECT_EQ(j["target"], "tracking");
  EXPECT_TRUE(j["cameras"]["simulated"].get<bool>());
  const auto history = sim.loop.depthHistory();
  ASSERT_FALSE(history.empty());
  EXPECT_NEAR(toJson(history.back())["depth_mm"].get<double>(), 600, 10);
}

TEST(LoopCommands, RunsOnItsOwnThread) {
  Config config = steppedConfig(100, "geometric");
  SimLoop sim(config);
  sim.loop.start();
  // Stepped simulation on the loop thread: as fast as it goes; wait for frames to count.
  for (int i = 0; i < 400 && sim.loop.status().frame < 10; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
  }
  EXPECT_GE(sim.loop.status().frame, 10u);
  EXPECT_TRUE(sim.loop.setMode("manual").isOk());
  sim.loop.stop();
  const auto frames = sim.loop.status().frame;
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(sim.loop.status().frame, frames);
}

}  // namespace
}  // namespace vergence::loop

// The procedures that watch the image instead of a face at a known place, on the stepped
// simulated head: self-calibration by rotation names a joint wired the wrong way round, and
// the timing procedure measures a camera latency the head was not told.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "loop_test_support.hpp"
#include "vergence/calibration/calibration_service.hpp"
#include "vergence/hub/frame_hub.hpp"
#include "vergence/sim/simulated_rig.hpp"

namespace vergence::calibration {
namespace {

// The simulator is built from `truth`; the head (loop, service) is told `head`.
struct SplitHead {
  SplitHead(const Config& truth, const Config& head)
      : config(head), rig(sim::makeSimulatedRig(truth)), loop(config, *rig, &hub),
        service(config, loop, *rig, hub) {}
  ~SplitHead() { std::filesystem::remove(config.calibration.file); }
  Config config;
  std::unique_ptr<sim::SimulatedRig> rig;
  hub::FrameHub hub;
  loop::ControlLoop loop;
  CalibrationService service;
};

Config procedureConfig(const std::string& name) {
  Config config = loop::testing::steppedConfig(100, "manual");
  config.calibration.file = (std::filesystem::temp_directory_path() /
                             ("vergence-" + name + "-" + std::to_string(::getpid()) + ".json"))
                                .string();
  return config;
}

nlohmann::json run(CalibrationService& service, const std::string& procedure) {
  service.startProcedure(procedure);
  return service.waitProcedure();
}

TEST(CalibrationProcedures, RotationOnARightlyWiredHeadReportsNoFault) {
  const Config config = procedureConfig("rotation-ok");
  SplitHead head(config, config);
  const nlohmann::json job = run(head.service, "rotation");
  ASSERT_EQ(job["state"], "done") << job.dump();
  EXPECT_TRUE(job["result"]["faults"].empty()) << job["result"].dump();
}

TEST(CalibrationProcedures, RotationNamesAnEyeWiredTheWrongWayRound) {
  Config truth = procedureConfig("rotation-reversed");
  Config told = truth;
  told.servos.joint(Joint::Left).direction = -truth.servos.joint(Joint::Left).direction;
  SplitHead head(truth, told);
  const nlohmann::json job = run(head.service, "rotation");
  ASSERT_EQ(job["state"], "done") << job.dump();
  ASSERT_FALSE(job["result"]["faults"].empty()) << job["result"].dump();
  const std::string words = job["result"]["faults"].dump();
  EXPECT_NE(words.find("left"), std::string::npos) << words;
  EXPECT_NE(words.find("direction"), std::string::npos) << words;
}

TEST(CalibrationProcedures, TimingMeasuresEachEyeAndLeavesTheCameraAsConfigured) {
  // What it measures is reported, not applied (its accuracy is not there yet: issue 9's note).
  Config truth = procedureConfig("timing");
  truth.sim.latency_ms = 120;
  truth.sim.stamp_exposure = false;  // arrival stamps: a camera that gives no time of its own
  SplitHead head(truth, truth);      // cameras.latency_ms stays unknown
  const nlohmann::json job = run(head.service, "timing");
  ASSERT_EQ(job["state"], "done") << job.dump();
  for (const char* eye : {"left", "right"}) {
    EXPECT_EQ(job["result"][eye]["trials"].size(), 6u) << job["result"].dump();
    EXPECT_TRUE(job["result"][eye]["latency_ms"].is_number()) << job["result"].dump();
  }
  EXPECT_EQ(job["result"]["applied"], false);
  EXPECT_FALSE(head.rig->cameras().status().left.latency_s.has_value());
}

}  // namespace
}  // namespace vergence::calibration

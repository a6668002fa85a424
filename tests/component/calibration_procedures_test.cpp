// The procedures that watch the image instead of a face at a known place, on the stepped
// simulated head: self-calibration by rotation names a joint wired the wrong way round, and
// the timing procedure measures a camera latency the head was not told.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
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

nlohmann::json run(CalibrationService& service, const std::string& procedure,
                   const nlohmann::json& options = nlohmann::json::object()) {
  service.startProcedure(procedure, options);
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

TEST(CalibrationProcedures, TimingMeasuresEachEyesLatencyToWithinAFrameAndAppliesIt) {
  Config truth = procedureConfig("timing");
  truth.sim.latency_ms = 120;
  truth.sim.stamp_exposure = false;  // arrival stamps: a camera that gives no time of its own
  SplitHead head(truth, truth);      // cameras.latency_ms stays unknown
  ASSERT_FALSE(head.rig->cameras().status().left.latency_s.has_value());
  const nlohmann::json job = run(head.service, "timing");
  ASSERT_EQ(job["state"], "done") << job.dump();
  std::printf("timing: %s\n", job["result"].dump().c_str());
  // Stepped, a frame arrives 120 ms after its exposure, between two exposures as a real one does.
  const double period_ms = 1000.0 / truth.cameras.fps;
  const double true_ms = 120.0;
  EXPECT_EQ(job["result"]["applied"], true);
  const rig::StereoCameraStatus cameras = head.rig->cameras().status();
  for (int e = 0; e < 2; ++e) {
    const char* eye = e == 0 ? "left" : "right";
    const nlohmann::json& r = job["result"][eye];
    EXPECT_EQ(r["trials"].size(), 6u) << r.dump();
    ASSERT_TRUE(r["latency_ms"].is_number()) << r.dump();
    EXPECT_NEAR(r["latency_ms"].get<double>(), true_ms, period_ms) << eye;
    ASSERT_TRUE(r["applied_ms"].is_number()) << r.dump();
    // Applied on the safe side: never less than the truth, at most a frame more.
    EXPECT_GE(r["applied_ms"].get<double>(), true_ms - 1.0) << eye;
    EXPECT_LE(r["applied_ms"].get<double>(), true_ms + period_ms) << eye;
    const rig::CameraState& state = e == 0 ? cameras.left : cameras.right;
    ASSERT_TRUE(state.latency_s.has_value()) << eye;
    EXPECT_NEAR(*state.latency_s * 1000, r["applied_ms"].get<double>(), 1e-6) << eye;
    EXPECT_EQ(state.latency_origin, rig::LatencyOrigin::Measured) << eye;
  }
  // Saved with the calibration, and forgotten with it.
  EXPECT_TRUE(head.service.current().latency_s[0].has_value());
  head.service.clear();
  EXPECT_FALSE(head.rig->cameras().status().left.latency_s.has_value());
}

TEST(CalibrationProcedures, ChessboardOnTheSimulatedHeadFindsEachEyesOwnLens) {
  // Seed 12's lenses differ from the configuration's 75 degrees and from each other (fx 427.6
  // and 418.7 against the nominal 417.0, principal points 7 px off, k1 of opposite signs).
  Config truth = procedureConfig("chessboard");
  truth.sim.profile = "seed-like";
  truth.sim.seed = 12;
  SplitHead head(truth, truth);
  const nlohmann::json job = run(head.service, "chessboard");
  ASSERT_EQ(job["state"], "done") << job.dump();
  EXPECT_EQ(job["result"]["source"], "the simulated board");
  const geometry::HeadCalibration applied = head.service.current();
  for (int e = 0; e < 2; ++e) {
    const char* eye = e == 0 ? "left" : "right";
    // The truth is the test's to read, never the server's.
    const geometry::CameraModel& lens = head.rig->renderer().camera(static_cast<geometry::Eye>(e));
    const nlohmann::json& r = job["result"][eye];
    ASSERT_TRUE(r.contains("fx")) << r.dump();
    std::printf("%s eye: %d boards, fx %.2f (true %.2f) cx %.2f (%.2f) cy %.2f (%.2f)\n", eye,
                r["boards_used"].get<int>(), r["fx"].get<double>(), lens.fx(),
                r["cx"].get<double>(), lens.cx(), r["cy"].get<double>(), lens.cy());
    EXPECT_GE(r["boards_used"].get<int>(), 15) << eye;
    EXPECT_NEAR(r["fx"].get<double>(), lens.fx(), 0.005 * lens.fx()) << eye;
    EXPECT_NEAR(r["cx"].get<double>(), lens.cx(), 1.0) << eye;
    EXPECT_NEAR(r["cy"].get<double>(), lens.cy(), 1.0) << eye;
    ASSERT_TRUE(applied.cameras[e].has_value()) << eye;
    EXPECT_DOUBLE_EQ(applied.cameras[e]->fx, r["fx"].get<double>()) << eye;
  }
  // The face is back where it stood, and forgetting the calibration forgets the lenses.
  EXPECT_EQ(head.rig->simulationState().show, "face");
  head.service.clear();
  EXPECT_FALSE(head.service.current().cameras[0].has_value());
}

TEST(CalibrationProcedures, ChessboardFromPhotosInAFolder) {
  // OpenCV's own 9x6 stereo pairs (tests/data/stereo-chessboard), 640x480 like the head.
  Config config = procedureConfig("chessboard-photos");
  SplitHead head(config, config);
  const nlohmann::json job =
      run(head.service, "chessboard",
          {{"folder", std::string(VERGENCE_TEST_DATA_DIR) + "/stereo-chessboard"}});
  ASSERT_EQ(job["state"], "done") << job.dump();
  for (const char* eye : {"left", "right"}) {
    const nlohmann::json& r = job["result"][eye];
    ASSERT_TRUE(r.contains("fx")) << r.dump();
    EXPECT_EQ(r["views"].size(), 8u) << eye;
    EXPECT_GE(r["boards_used"].get<int>(), 7) << eye;
    EXPECT_LT(r["rms_px"].get<double>(), 0.5) << eye;
    // These webcams' lenses: about 535 px (OpenCV's stereo_calib sample finds 533-537).
    std::printf("%s photos: %d boards, fx %.2f, rms %.3f px\n", eye, r["boards_used"].get<int>(),
                r["fx"].get<double>(), r["rms_px"].get<double>());
    EXPECT_NEAR(r["fx"].get<double>(), 535, 15) << eye;
  }
}

TEST(CalibrationProcedures, ChessboardRefusesBadOptionsNamingThem) {
  Config config = procedureConfig("chessboard-options");
  SplitHead head(config, config);
  const auto refusal = [&](const nlohmann::json& options) {
    try {
      head.service.startProcedure("chessboard", options);
    } catch (const BadProcedureOptions& e) {
      return std::string(e.what());
    }
    head.service.waitProcedure();
    return std::string("accepted");
  };
  EXPECT_NE(refusal({{"colums", 9}}).find("colums"), std::string::npos);
  EXPECT_NE(refusal({{"columns", 6}, {"rows", 6}}).find("must differ"), std::string::npos);
  EXPECT_NE(refusal({{"boards", 2}}).find("boards"), std::string::npos);
  EXPECT_NE(refusal({{"folder", 3}}).find("folder"), std::string::npos);
  EXPECT_THROW(head.service.startProcedure("timing", {{"seconds", 3}}), BadProcedureOptions);
  // A folder without photos fails the job, with the folder named.
  const nlohmann::json job = run(head.service, "chessboard", {{"folder", "/nonexistent-boards"}});
  EXPECT_EQ(job["state"], "failed");
  EXPECT_NE(job["message"].get<std::string>().find("/nonexistent-boards"), std::string::npos);
}

}  // namespace
}  // namespace vergence::calibration

// Calibration from known distances on the simulated head with a real head's errors (neutral
// and scale of every joint, FoV, principal point, distortion, deadband, noise): through the
// same service the API uses, on a stepped loop. Uncalibrated it reads depth far off; after
// three samples at distances that are not the ones tested, within the figures.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <utility>

#include "loop_test_support.hpp"
#include "vergence/calibration/calibration_json.hpp"
#include "vergence/calibration/calibration_service.hpp"
#include "vergence/calibration/sampler.hpp"
#include "vergence/experiment/fixation.hpp"

namespace vergence::calibration {
namespace {

using loop::RuntimeParameters;

// The procedures read frames from a hub; these tests only sample, so nothing publishes to it.
const hub::FrameHub hub;

Config seedLikeConfig(unsigned seed, double baseline_mm = 100) {
  Config config = loop::testing::steppedConfig(baseline_mm, "geometric");
  config.sim.profile = "seed-like";
  config.sim.seed = seed;
  config.calibration.file = (std::filesystem::temp_directory_path() /
                             ("vergence-calibration-test-" + std::to_string(::getpid()) + ".json"))
                                .string();
  return config;
}

double depthErrorAt(loop::testing::SimLoop& sim, double distance_mm) {
  const experiment::FixationResult r = experiment::fixateOn(sim.loop, *sim.rig, {0, 0, distance_mm}, 400, 6);
  EXPECT_TRUE(r.converged) << distance_mm;
  return r.depth_mm ? *r.depth_mm - distance_mm : 1e9;
}

TEST(CalibrationOnTheSimulatedHead, ThreeKnownDistancesCutTheDepthErrorTenfold) {
  const Config config = seedLikeConfig(3);
  loop::testing::SimLoop sim(config);
  CalibrationService service(config, sim.loop, *sim.rig, hub);
  const double before_far = depthErrorAt(sim, 1200);
  const double before_near = depthErrorAt(sim, 300);
  std::printf("uncalibrated: %.1f mm at 300 mm, %.1f mm at 1200 mm\n", before_near, before_far);
  EXPECT_GT(std::abs(before_far), 30.0);  // the head really is off

  for (double d : {220.0, 450.0, 1100.0}) {
    sim.rig->placeTarget({0, 0, d});
    const CalibrationSample s = service.addSample({0, 0, d}, true);
    EXPECT_EQ(s.frames, SamplerOptions{}.average_frames);
  }
  const nlohmann::json fit = service.solve();
  std::printf("fit: %s\n", fit["parameters"].dump().c_str());
  for (const auto& r : fit["residuals"]) EXPECT_LT(std::abs(r["depth_mm"].get<double>()), 5.0);

  // Measured: 0.37, 0.23, -1.88 mm (0.12 %, 0.03 %, 0.16 %; with 8 frames a sample it was
  // 0.4, -5.3, -15.8 mm). Asserted: a tenth of the error or better, and the 0.5 %.
  const double after_near = depthErrorAt(sim, 300);
  const double after_middle = depthErrorAt(sim, 700);
  const double after_far = depthErrorAt(sim, 1200);
  std::printf("calibrated: %.2f mm at 300, %.2f at 700, %.2f at 1200 mm\n", after_near,
              after_middle, after_far);
  EXPECT_LT(std::abs(after_near), 0.1 * std::abs(before_near));
  EXPECT_LT(std::abs(after_far), 0.1 * std::abs(before_far));
  for (const auto& [error, distance] : {std::pair{after_near, 300.0}, std::pair{after_middle, 700.0},
                                        std::pair{after_far, 1200.0}}) {
    EXPECT_LT(std::abs(error), 0.005 * distance) << distance;
  }
  std::filesystem::remove(config.calibration.file);
}

// The contract's other form of a sample: `point_mm`, a face placed off the axis (the operator
// knows where it stands, not only how far). Most of the samples off to a side and up or down,
// one straight ahead: the fit then has the neck's offsets and the tilt's scale to find as well.
// Measured (seed 5): 0.13 mm at 300 mm and 1.25 mm at 1200 mm straight ahead (19.3 mm there
// before), and the off-axis point 7.5 mm off where it was 12.7, most of it vertical: the face
// point the head follows is held by an anchor patch, which after the face was placed at other
// distances lies some millimetres off the face's centre (9 mm below it at 40 cm on the ideal
// head, after 75 cm), so the samples' known points are not quite the points fixated.
TEST(CalibrationOnTheSimulatedHead, KnownPointsOffTheAxisCalibrateTheDepthAndThePoint) {
  const Config config = seedLikeConfig(5);
  loop::testing::SimLoop sim(config);
  CalibrationService service(config, sim.loop, *sim.rig, hub);
  const cv::Vec3d off_axis{120, -60, 750};
  const auto pointErrorAt = [&](const cv::Vec3d& point) {
    const experiment::FixationResult r = experiment::fixateOn(sim.loop, *sim.rig, point, 400, 6);
    EXPECT_TRUE(r.converged) << point;
    const auto seen = sim.loop.status().fixation_mm;
    EXPECT_TRUE(seen.has_value());
    if (seen) {
      const cv::Vec3d off = *seen - point;
      std::printf("at (%.0f, %.0f, %.0f): off by (%.2f, %.2f, %.2f) mm\n", point[0], point[1],
                  point[2], off[0], off[1], off[2]);
    }
    return seen ? cv::norm(*seen - point) : 1e9;
  };
  const double before_far = std::abs(depthErrorAt(sim, 1200));
  const double before_off = pointErrorAt(off_axis);
  std::printf("uncalibrated: %.1f mm at 1200 mm, %.1f mm off the axis\n", before_far, before_off);
  EXPECT_GT(before_far, 10.0);  // the head really is off

  for (const cv::Vec3d& point : {cv::Vec3d{0, 0, 250}, cv::Vec3d{-150, 40, 450},
                                 cv::Vec3d{160, -50, 650}, cv::Vec3d{-120, -70, 1000}}) {
    sim.rig->placeTarget(point);
    const CalibrationSample s = service.addSample(point, false);
    EXPECT_FALSE(s.straight_ahead);
  }
  const nlohmann::json fit = service.solve();
  std::printf("fit: %s\n", fit["parameters"].dump().c_str());
  for (const auto& r : fit["residuals"]) EXPECT_LT(std::abs(r["depth_mm"].get<double>()), 10.0);

  const double after_near = std::abs(depthErrorAt(sim, 300));
  const double after_far = std::abs(depthErrorAt(sim, 1200));
  const double after_off = pointErrorAt(off_axis);
  std::printf("calibrated: %.2f mm at 300, %.2f at 1200 mm, %.2f mm off the axis\n", after_near,
              after_far, after_off);
  EXPECT_LT(after_far, 0.2 * before_far);
  EXPECT_LT(after_near, 0.005 * 300);
  EXPECT_LT(after_far, 0.005 * 1200);
  EXPECT_LT(after_off, 0.8 * before_off);
  EXPECT_LT(after_off, 0.015 * cv::norm(off_axis));
  std::filesystem::remove(config.calibration.file);
}

TEST(CalibrationOnTheSimulatedHead, AHeadThatNeverHoldsStillLongEnoughGivesItsLongestStillRun) {
  // More frames asked for than the timeout leaves: the sample is the still run it got (the
  // fixation's first frames are not still), not a 504.
  const Config config = seedLikeConfig(3);
  loop::testing::SimLoop sim(config);
  sim.rig->placeTarget({0, 0, 450});
  SamplerOptions options;
  options.timeout_s = 3.0;           // 90 frames at 30 fps
  options.average_frames = 100000;
  const CalibrationSample s = takeSample(sim.loop, {0, 0, 450}, true, options, {});
  EXPECT_GE(s.frames, options.min_average_frames);
  EXPECT_LT(s.frames, 90);
  const loop::LoopStatus now = sim.loop.status();  // held where the run was
  for (int j = 0; j < 4; ++j) EXPECT_EQ(s.targets[j], now.servos[j].position_qus) << j;
  // And with fewer still frames than the least it takes, the contract's 504.
  options.timeout_s = 0.2;  // 6 frames
  options.min_average_frames = 8;
  try {
    takeSample(sim.loop, {0, 0, 450}, true, options, {});
    ADD_FAILURE() << "a sample from fewer frames than min_average_frames";
  } catch (const SampleError& e) {
    EXPECT_EQ(e.status(), 504);
  }
}

TEST(CalibrationOnTheSimulatedHead, TheFileIsLoadedAtStartAndRefusedForAnotherBaseline) {
  const Config config = seedLikeConfig(5);
  {
    loop::testing::SimLoop sim(config);
    CalibrationService service(config, sim.loop, *sim.rig, hub);
    for (double d : {250.0, 800.0}) {
      sim.rig->placeTarget({0, 0, d});
      service.addSample({0, 0, d}, true);
    }
    service.solve();
    ASSERT_TRUE(std::filesystem::exists(config.calibration.file));
  }
  {
    loop::testing::SimLoop sim(config);
    CalibrationService service(config, sim.loop, *sim.rig, hub);
    service.load();
    EXPECT_EQ(service.refusal(), "");
    EXPECT_EQ(service.describe()["state"], "fitted");
    EXPECT_NE(service.current().joints[static_cast<int>(Joint::Left)].offset_deg, 0.0);
  }
  {
    Config other = config;
    other.rig.baseline_mm = 250;
    loop::testing::SimLoop sim(other);
    CalibrationService service(other, sim.loop, *sim.rig, hub);
    service.load();
    EXPECT_NE(service.refusal().find("baseline"), std::string::npos) << service.refusal();
    EXPECT_EQ(service.describe()["state"], "nominal");
    EXPECT_EQ(service.current().joints[static_cast<int>(Joint::Left)].offset_deg, 0.0);
  }
  {
    loop::testing::SimLoop sim(config);
    CalibrationService service(config, sim.loop, *sim.rig, hub);
    service.load();
    service.clear();
    EXPECT_FALSE(std::filesystem::exists(config.calibration.file));
    EXPECT_EQ(service.describe()["state"], "nominal");
  }
}

// A latency the loop learnt from its moves (arrival stamps, nobody told it) is the loop's, not
// the calibration's: a fit of the known distances, and forgetting the fit, leave it in place.
// (Each once set the camera back to an unknown latency, and pursuit after the contract's
// calibration used no frame taken while moving.)
TEST(CalibrationOnTheSimulatedHead, ALatencyTheLoopLearntOutlivesTheFitAndItsDeletion) {
  Config config = seedLikeConfig(11);
  config.sim.latency_ms = 100;
  config.sim.stamp_exposure = false;
  loop::testing::SimLoop sim(config);
  CalibrationService service(config, sim.loop, *sim.rig, hub);
  for (double d : {250.0, 450.0, 800.0}) {
    sim.rig->placeTarget({0, 0, d});
    service.addSample({0, 0, d}, true);
  }
  const rig::CameraState learnt = sim.loop.status().cameras.left;
  ASSERT_EQ(learnt.latency_origin, rig::LatencyOrigin::Measured) << "learnt while sampling";
  ASSERT_TRUE(learnt.latency_s);
  EXPECT_GE(*learnt.latency_s, 0.100);

  const auto expectStillLearnt = [&](const char* after) {
    sim.loop.step();
    const loop::LoopStatus status = sim.loop.status();
    EXPECT_EQ(status.cameras.left.latency_origin, rig::LatencyOrigin::Measured) << after;
    ASSERT_TRUE(status.cameras.left.latency_s) << after;
    EXPECT_NEAR(*status.cameras.left.latency_s, *learnt.latency_s, 0.006) << after;
    EXPECT_LT(status.cameras.left.timing_uncertainty_s, 0.01) << after;
    EXPECT_TRUE(status.latency_learning[0].learning) << after;
  };
  service.solve();
  expectStillLearnt("the fit");
  service.clear();
  expectStillLearnt("forgetting the fit");
  std::filesystem::remove(config.calibration.file);
}

TEST(CalibrationOnTheSimulatedHead, ASampleNeedsAnAutomaticModeAndAFace) {
  Config config = seedLikeConfig(7);
  loop::testing::SimLoop sim(config);
  CalibrationService service(config, sim.loop, *sim.rig, hub);
  ASSERT_TRUE(sim.loop.setMode("manual").isOk());
  sim.loop.step();
  try {
    service.addSample({0, 0, 500}, true);
    FAIL() << "a sample in manual mode";
  } catch (const SampleError& e) {
    EXPECT_EQ(e.status(), 409);
    EXPECT_EQ(e.error(), "manual mode");
  }
  ASSERT_TRUE(sim.loop.setMode("geometric").isOk());
  // A detector that takes nothing smaller than the frame for a face: nothing in view (a real
  // room's clutter can hold a false face, which the loop would fixate).
  RuntimeParameters parameters = sim.loop.runtimeParameters();
  parameters.detector.min_size_px = 2000;
  ASSERT_TRUE(sim.loop.setRuntimeParameters(parameters).isOk());
  try {
    service.addSample({0, 0, 500}, true);
    FAIL() << "a sample with no face";
  } catch (const SampleError& e) {
    EXPECT_EQ(e.status(), 409);
    EXPECT_EQ(e.error(), "no face");
  }
  EXPECT_EQ(service.describe()["samples"].size(), 0u);
  EXPECT_THROW(service.solve(), TooFewSamples);
}

}  // namespace
}  // namespace vergence::calibration

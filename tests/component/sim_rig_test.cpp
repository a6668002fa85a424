// The simulated rig as the loop meets it: stepped mode is deterministic under a seed and
// advances the simulated clock by 1/fps per frame; placeTarget shows in simulationState with
// its true depth; the cameras see the physical (not the commanded) angles; noise and blur only
// in seed-like; latency delays frames; real-time mode delivers.
#include "vergence/build_paths.hpp"
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "vergence/geometry/joint_mapping.hpp"
#include "vergence/sim/simulated_rig.hpp"

namespace vergence::sim {
namespace {

Config stepped(const std::string& profile = "ideal", unsigned seed = 3) {
  Config config;
  config.servos = defaultServos();
  config.cameras.width = 320;
  config.cameras.height = 240;
  config.sim.realtime = false;
  config.sim.profile = profile;
  config.sim.seed = seed;
  config.sim.face_image = std::string(VERGENCE_TEST_DATA_DIR) + "/astronaut-head.png";
  return config;
}

rig::JointPositions neutralPlus(const Config& config, double pan_deg) {
  rig::JointPositions targets{};
  for (Joint joint : kAllJoints)
    targets[static_cast<int>(joint)] = config.servos.joint(joint).neutral_qus;
  targets[0] = geometry::angleToClampedPosition(config.servos.joint(Joint::Pan), pan_deg);
  return targets;
}

double maxDifference(const cv::Mat& a, const cv::Mat& b) {
  return cv::norm(a, b, cv::NORM_INF);
}

TEST(SimRig, SteppedModeIsDeterministicUnderASeed) {
  const Config config = stepped("seed-like", 11);
  auto a = makeSimulatedRig(config), b = makeSimulatedRig(config),
       c = makeSimulatedRig(stepped("seed-like", 12));
  for (auto* r : {a.get(), b.get(), c.get()}) r->servos().setTargets(neutralPlus(config, 8));
  for (int i = 0; i < 6; ++i) {
    const auto fa = a->cameras().next(1), fb = b->cameras().next(1), fc = c->cameras().next(1);
    ASSERT_TRUE(fa && fb && fc);
    EXPECT_EQ(maxDifference(fa->left.image, fb->left.image), 0) << "frame " << i;
    EXPECT_EQ(maxDifference(fa->right.image, fb->right.image), 0) << "frame " << i;
    EXPECT_EQ(fa->left.timestamp_s, fb->left.timestamp_s);
    EXPECT_GT(maxDifference(fa->left.image, fc->left.image),
              0);  // another seed, another room and noise
  }
  EXPECT_EQ(a->simulationState().target_mm, b->simulationState().target_mm);
}

TEST(SimRig, EachFrameAdvancesTheSimulatedClockByOneFramePeriod) {
  Config config = stepped();
  config.cameras.fps = 25;
  auto r = makeSimulatedRig(config);
  ASSERT_TRUE(r->stepped());
  EXPECT_EQ(r->clock().now(), 0);
  for (int i = 1; i <= 10; ++i) {
    const auto frame = r->cameras().next(1);
    ASSERT_TRUE(frame);
    EXPECT_NEAR(r->clock().now(), i / 25.0, 1e-12);
    EXPECT_NEAR(frame->left.timestamp_s, i / 25.0, 1e-12);
    EXPECT_EQ(frame->left.timestamp_s, frame->right.timestamp_s);
    EXPECT_EQ(frame->left.sequence, static_cast<std::uint64_t>(i));
  }
  EXPECT_EQ(r->cameras().status().left.frames, 10u);
  EXPECT_NEAR(r->cameras().status().left.fps, 25, 1e-6);
}

TEST(SimRig, PlacedTargetAndItsTrueDepthForThePhysicalHead) {
  const Config config = stepped();
  auto r = makeSimulatedRig(config);
  r->placeTarget({100, -40, 800});
  rig::SimulationState s = r->simulationState();
  EXPECT_EQ(s.target_mm, cv::Vec3d(100, -40, 800));
  EXPECT_EQ(s.motion, "fixed");
  EXPECT_EQ(s.profile, "ideal");
  EXPECT_NEAR(s.true_depth_mm, 800, 1e-9);  // pan = tilt = 0: depth is z
  // Pan 20 degrees: one frame later (1/30 s at 500 deg/s) the horn is still on its way, and
  // the frame shows it there; well under a second later it has arrived.
  r->servos().setTargets(neutralPlus(config, 20));
  const auto moving = r->cameras().next(1);
  const double mid_pan = r->physicalAngles(moving->left.timestamp_s).pan_deg;
  EXPECT_GT(mid_pan, 5);
  EXPECT_LT(mid_pan, 19);
  const cv::Mat mid_view = r->renderer().render(r->physicalAngles(moving->left.timestamp_s),
                                                geometry::Eye::Left, {100, -40, 800});
  EXPECT_EQ(cv::norm(moving->left.image, mid_view, cv::NORM_INF), 0);
  for (int i = 0; i < 30; ++i) r->cameras().next(1);
  s = r->simulationState();
  const double pan = s.physical.pan_deg * M_PI / 180;
  EXPECT_NEAR(s.physical.pan_deg, 20, 0.05);
  EXPECT_NEAR(s.true_depth_mm, 100 * std::sin(pan) + 800 * std::cos(pan), 1e-6);
  EXPECT_NEAR(s.commanded.pan_deg, 20, 0.05);
}

TEST(SimRig, TheCamerasSeeThePhysicalAnglesNotTheCommandedOnes) {
  const Config config = stepped("seed-like", 5);
  auto r = makeSimulatedRig(config);
  const ErrorProfile& p = r->profile();
  r->cameras().next(1);
  const rig::SimulationState s = r->simulationState();
  // Commanded neutral: the horns sit at the profile's neutral offsets.
  EXPECT_NEAR(s.commanded.pan_deg, 0, 1e-9);
  EXPECT_NEAR(s.physical.pan_deg, p.neutral_offset_deg[0], 1e-9);
  EXPECT_NEAR(s.physical.left_deg, p.neutral_offset_deg[2], 1e-9);
  // The frame is the physical view: it matches the clean render at the physical angles
  // (up to the sensor's noise) far better than one at the commanded angles.
  Config clean_config = config;
  clean_config.sim.noise_sigma = 0.0;
  clean_config.sim.blur_sigma = 0.0;
  auto clean = makeSimulatedRig(clean_config);
  clean->placeTarget({0, 0, 700});
  const auto frame = clean->cameras().next(1);
  const cv::Vec3d target(0, 0, 700);
  const cv::Mat physical = clean->renderer().render(clean->physicalAngles(frame->left.timestamp_s),
                                                    geometry::Eye::Left, target);
  const cv::Mat commanded =
      clean->renderer().render(geometry::HeadAngles{}, geometry::Eye::Left, target);
  EXPECT_EQ(maxDifference(frame->left.image, physical), 0);
  EXPECT_GT(maxDifference(frame->left.image, commanded), 0);
}

TEST(SimRig, NoiseAndBlurOnlyInSeedLike) {
  for (const std::string profile : {"ideal", "seed-like"}) {
    auto r = makeSimulatedRig(stepped(profile));
    r->placeTarget({0, 0, 600});
    const auto frame = r->cameras().next(1);
    ASSERT_TRUE(frame);
    const cv::Mat clean = r->renderer().render(r->physicalAngles(frame->left.timestamp_s),
                                               geometry::Eye::Left, {0, 0, 600});
    const double mean_error = cv::norm(frame->left.image, clean, cv::NORM_L1) / clean.total() / 3;
    if (profile == "ideal") {
      EXPECT_EQ(mean_error, 0);
    } else {
      EXPECT_GT(mean_error, 1.0);  // noise of 2 grey levels and a slight blur
      cv::Mat lap_frame, lap_clean;
      cv::Mat blurred_only;
      cv::GaussianBlur(clean, blurred_only, {0, 0}, r->profile().blur_sigma);
      EXPECT_LT(cv::norm(frame->left.image, blurred_only, cv::NORM_L1),
                cv::norm(frame->left.image, clean, cv::NORM_L1));  // blurred, not just noisy
    }
  }
}

TEST(SimRig, LatencyDeliversFramesExposedEarlier) {
  Config config = stepped();
  config.sim.latency_frames = 2;
  config.cameras.fps = 20;
  auto r = makeSimulatedRig(config);
  r->placeTarget({0, 0, 600});
  double last = -1e9;
  for (int i = 1; i <= 6; ++i) {
    const auto frame = r->cameras().next(1);
    ASSERT_TRUE(frame);
    EXPECT_NEAR(frame->left.timestamp_s, (i - 2) / 20.0, 1e-12);  // exposed two frames ago
    EXPECT_NEAR(frame->left.arrival_s, i / 20.0, 1e-12);
    EXPECT_NEAR(r->clock().now(), i / 20.0, 1e-12);
    EXPECT_GT(frame->left.timestamp_s, last);
    last = frame->left.timestamp_s;
  }
  // The target moves: the frame delivered now still shows it where it was two frames ago.
  r->placeTarget({120, 0, 600});
  const auto stale = r->cameras().next(1);
  r->cameras().next(1);
  const auto fresh = r->cameras().next(1);
  const cv::Mat before =
      r->renderer().render(r->physicalAngles(0), geometry::Eye::Left, {0, 0, 600});
  EXPECT_EQ(maxDifference(stale->left.image, before), 0);
  EXPECT_GT(maxDifference(fresh->left.image, before), 0);
}

TEST(SimRig, ALatencyInMillisecondsArrivesThatLateWithTheExposureStamped) {
  Config config = stepped();
  config.cameras.fps = 20;
  config.sim.latency_ms = 150;  // three frames of 50 ms
  auto r = makeSimulatedRig(config);
  for (int i = 1; i <= 5; ++i) {
    const auto frame = r->cameras().next(1);
    ASSERT_TRUE(frame);
    const double now = i / 20.0;
    EXPECT_NEAR(frame->left.arrival_s, now, 1e-9);
    EXPECT_NEAR(frame->left.timestamp_s, now - 0.15, 1e-9);  // the stamp is the exposure
    EXPECT_EQ(frame->left.timestamp_source, rig::TimestampSource::Simulated);
    EXPECT_EQ(frame->right.timestamp_source, rig::TimestampSource::Simulated);
    EXPECT_EQ(frame->left.timing_uncertainty_s, 0);
  }
  const rig::StereoCameraStatus status = r->cameras().status();
  EXPECT_EQ(status.left.timestamp_source, rig::TimestampSource::Simulated);
  EXPECT_EQ(status.left.latency_origin, rig::LatencyOrigin::Unknown);  // nothing was configured
}

TEST(SimRig, SteppedALatencyBetweenFramePeriodsArrivesBetweenExposures) {
  // A 70 ms camera at 20 fps: each frame arrives 70 ms after its exposure, 20 ms after the next
  // exposure, not at the one after (100 ms); the clock stands at the arrival.
  Config config = stepped();
  config.cameras.fps = 20;
  config.sim.latency_ms = 70;
  auto r = makeSimulatedRig(config);
  double last_arrival = -1;
  for (int i = 1; i <= 8; ++i) {
    const auto frame = r->cameras().next(1);
    ASSERT_TRUE(frame);
    EXPECT_GT(frame->left.arrival_s, last_arrival);
    last_arrival = frame->left.arrival_s;
    if (i < 3) continue;  // the pipeline's first frames, exposed before the start
    EXPECT_NEAR(frame->left.arrival_s - frame->left.timestamp_s, 0.07, 1e-9) << i;
    EXPECT_NEAR(r->clock().now(), frame->left.arrival_s, 1e-9) << i;
    // Exposures stay on the frame clock.
    const double ticks = frame->left.timestamp_s * 20;
    EXPECT_NEAR(ticks, std::round(ticks), 1e-6) << i;
  }
}

TEST(SimRig, ArrivalStampsHideTheExposureAndOnlyTheConfiguredLatencyCorrectsThem) {
  Config config = stepped();
  config.cameras.fps = 20;
  config.sim.latency_ms = 100;
  config.sim.stamp_exposure = false;
  auto r = makeSimulatedRig(config);
  auto frame = r->cameras().next(1);
  ASSERT_TRUE(frame);
  // Told nothing, the head can only take the arrival, and says how unsure that is.
  EXPECT_EQ(frame->left.timestamp_source, rig::TimestampSource::Arrival);
  EXPECT_NEAR(frame->left.timestamp_s, frame->left.arrival_s, 1e-12);
  EXPECT_NEAR(frame->left.arrival_s, 0.05, 1e-9);
  EXPECT_DOUBLE_EQ(frame->left.timing_uncertainty_s, rig::kUnknownArrivalLatencyUncertaintyS);

  // A measured latency (calibration's) is applied from the next frame on, per eye; the
  // simulator's truth is not consulted: a wrong value gives a wrong stamp.
  r->cameras().setLatencyS(0, 0.1);
  r->cameras().setLatencyS(1, 0.07);
  frame = r->cameras().next(1);
  EXPECT_NEAR(frame->left.timestamp_s, frame->left.arrival_s - 0.1, 1e-12);
  EXPECT_NEAR(frame->right.timestamp_s, frame->right.arrival_s - 0.07, 1e-12);
  EXPECT_DOUBLE_EQ(frame->left.timing_uncertainty_s, rig::kKnownLatencyUncertaintyS);
  rig::StereoCameraStatus status = r->cameras().status();
  EXPECT_EQ(status.left.latency_origin, rig::LatencyOrigin::Measured);
  EXPECT_DOUBLE_EQ(*status.right.latency_s, 0.07);
  EXPECT_EQ(status.left.timestamp_source, rig::TimestampSource::Arrival);
  EXPECT_DOUBLE_EQ(status.left.timing_uncertainty_s, rig::kKnownLatencyUncertaintyS);
  EXPECT_THROW(r->cameras().setLatencyS(2, 0.1), std::out_of_range);

  // Forgotten: back to the configuration, which has none.
  r->cameras().setLatencyS(0, std::nullopt);
  frame = r->cameras().next(1);
  EXPECT_NEAR(frame->left.timestamp_s, frame->left.arrival_s, 1e-12);
  EXPECT_EQ(r->cameras().status().left.latency_origin, rig::LatencyOrigin::Unknown);
}

TEST(SimRig, TheConfiguredLatencyCorrectsArrivalStamps) {
  Config config = stepped();
  config.cameras.fps = 20;
  config.sim.latency_ms = 100;
  config.sim.stamp_exposure = false;
  config.cameras.left_latency_ms = config.cameras.right_latency_ms = 100;
  auto r = makeSimulatedRig(config);
  for (int i = 1; i <= 3; ++i) {
    const auto frame = r->cameras().next(1);
    ASSERT_TRUE(frame);
    EXPECT_NEAR(frame->left.timestamp_s, i / 20.0 - 0.1, 1e-9);  // the true exposure
  }
  const rig::StereoCameraStatus status = r->cameras().status();
  EXPECT_EQ(status.left.latency_origin, rig::LatencyOrigin::Configured);
  EXPECT_DOUBLE_EQ(*status.left.latency_s, 0.1);
}

TEST(SimRig, MotionAndRealTimeDelivery) {
  Config config = stepped();
  config.sim.realtime = true;
  config.sim.target.motion = SimMotion::Circle;
  auto r = makeSimulatedRig(config);
  ASSERT_FALSE(r->stepped());
  EXPECT_EQ(r->simulationState().motion, "circle");
  std::uint64_t last = 0;
  double last_time = -1e18;
  for (int i = 0; i < 3; ++i) {
    const auto frame = r->cameras().next(5.0);
    ASSERT_TRUE(frame);
    EXPECT_GT(frame->left.sequence, last);
    EXPECT_GT(frame->left.timestamp_s, last_time);
    EXPECT_GE(frame->left.arrival_s, frame->left.timestamp_s);
    last = frame->left.sequence;
    last_time = frame->left.timestamp_s;
  }
  EXPECT_TRUE(r->cameras().status().simulated);
  SimTargetConfig line;
  line.motion = SimMotion::Line;
  r->setTargetMotion(line);
  EXPECT_EQ(r->simulationState().motion, "line");
}

TEST(SimRig, InRealTimeAFrameNeverArrivesBeforeItsLatencyHasPassed) {
  Config config = stepped();
  config.sim.realtime = true;
  config.sim.latency_ms = 60;
  auto r = makeSimulatedRig(config);
  for (int i = 0; i < 4; ++i) {
    const auto frame = r->cameras().next(5.0);
    ASSERT_TRUE(frame);
    EXPECT_GE(frame->left.arrival_s - frame->left.timestamp_s, 0.06 - 1e-9);
    EXPECT_LE(frame->left.arrival_s, r->clock().now());
  }
}

TEST(SimRig, UnknownProfileIsRefusedNamingTheKey) {
  Config config = stepped();
  config.sim.profile = "fancy";
  EXPECT_THROW(makeSimulatedRig(config), std::invalid_argument);
  config = stepped();
  config.sim.face_image = "/nonexistent/face.png";
  EXPECT_THROW(makeSimulatedRig(config), std::runtime_error);
}

}  // namespace
}  // namespace vergence::sim

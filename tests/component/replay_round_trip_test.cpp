// Record then replay: a run on the simulated rig recorded through the real loop and recorder,
// then played back as the cameras of a new loop (stepped, servos a dry run). The replayed loop
// finds the same faces on the same frames, and the JPEGs pass through a second recording
// byte for byte (no re-encode).
#include <gtest/gtest.h>

#include <cmath>

#include "component/loop_test_support.hpp"
#include "unit/recording_test_support.hpp"
#include "vergence/app/replay_rig.hpp"
#include "vergence/app/replay_runner.hpp"
#include "vergence/record/recorder.hpp"
#include "vergence/record/replay_report.hpp"

namespace vergence::testing {
namespace {

namespace fs = std::filesystem;

Config roundTripConfig(const std::string& mode) {
  Config config = loop::testing::steppedConfig(100, mode);
  config.cameras.width = 320;
  config.cameras.height = 240;
  config.sim.target.position_mm = {40, -20, 700};
  return config;
}

// Runs `frames` stepped cycles of `config`'s loop on `rig` with a recording running.
std::string record(const Config& config, rig::Rig& rig, const fs::path& dir, int frames) {
  record::Recorder recorder(config.recordings, dir.string(), rig.cameras().width(),
                            rig.cameras().height());
  loop::ControlLoop loop(config, rig, &recorder);
  record::StartRequest request;
  request.config = config;
  const auto started = recorder.start(request);
  if (started.code != record::StartOutcome::Code::Started) throw std::runtime_error(started.detail);
  for (int i = 0; i < frames; ++i) loop.step(1.0);
  const auto done = recorder.stop();
  if (!done || done->dropped != 0) throw std::runtime_error("the recording lost frames");
  return done->folder;
}

TEST(ReplayRoundTrip, TheReplayedLoopFindsTheSameFaces) {
  TempDir dir;
  const Config config = roundTripConfig("manual");
  auto rig = sim::makeSimulatedRig(config);
  const std::string folder = record(config, *rig, dir.path(), 40);

  const auto recording = rig::Recording::open(folder);
  ASSERT_EQ(recording->frames().size(), 40u);
  const app::ReplayResult replay = app::replayRecording(config, folder);
  EXPECT_EQ(replay.error, "");
  ASSERT_EQ(replay.frames.size(), 40u);
  int faces = 0;
  for (std::size_t i = 0; i < replay.frames.size(); ++i) {
    ASSERT_EQ(replay.frames[i].index, i);
    const rig::RecordedFrame& recorded = recording->frames()[i];
    const loop::Annotations& replayed = replay.frames[i].annotations;
    EXPECT_EQ(replayed.processed, recorded.processed) << "frame " << i;
    for (int eye = 0; eye < 2; ++eye) {
      ASSERT_EQ(replayed.faces[eye].has_value(), recorded.faces[eye].has_value())
          << "frame " << i << " eye " << eye;
      if (!recorded.faces[eye]) continue;
      ++faces;
      // The same picture, once through JPEG: the same face, its box moved a pixel or two (1.58 px
      // measured since the simulated lenses render their distortion; not yet understood why it
      // is one constant offset rather than jitter: issue 12's note).
      const cv::Point2d d = replayed.faces[eye]->centre - recorded.faces[eye]->centre;
      EXPECT_LE(std::hypot(d.x, d.y), 2.0) << "frame " << i << " eye " << eye;
    }
    ASSERT_EQ(replayed.depth_mm.has_value(), recorded.depth_mm.has_value()) << "frame " << i;
    if (recorded.depth_mm) {
      EXPECT_NEAR(*replayed.depth_mm, *recorded.depth_mm, 5.0) << "frame " << i;
    }
    EXPECT_EQ(replayed.targets_qus, recorded.targets_qus)
        << "manual mode: the head stays where it was";
  }
  EXPECT_GT(faces, 70) << "the face is in view of both eyes on (nearly) every frame";
}

TEST(ReplayRoundTrip, TheJpegBytesPassThroughASecondRecording) {
  TempDir dir;
  Config config = roundTripConfig("geometric");
  auto rig = sim::makeSimulatedRig(config);
  const std::string first = record(config, *rig, dir.path() / "first", 20);

  Config replay_config = config;
  replay_config.cameras.left = replay_config.cameras.right = "replay:" + first;
  replay_config.recordings.replay_realtime = false;
  replay_config.recordings.replay_loop = false;
  app::ReplayRig replay_rig(replay_config);
  const std::string second = record(replay_config, replay_rig, dir.path() / "second", 20);

  EXPECT_EQ(readText(fs::path(second) / "left.mjpeg"), readText(fs::path(first) / "left.mjpeg"));
  EXPECT_EQ(readText(fs::path(second) / "right.mjpeg"), readText(fs::path(first) / "right.mjpeg"));
  // The recorded exposure times too, moved by one constant onto the replaying clock.
  const auto a = rig::Recording::open(first), b = rig::Recording::open(second);
  ASSERT_EQ(b->frames().size(), a->frames().size());
  const double shift = b->frames()[0].eyes[0].t_s - a->frames()[0].eyes[0].t_s;
  for (std::size_t i = 0; i < a->frames().size(); ++i) {
    for (int eye = 0; eye < 2; ++eye) {
      EXPECT_NEAR(b->frames()[i].eyes[eye].t_s - a->frames()[i].eyes[eye].t_s, shift, 1e-9) << i;
    }
  }
}

TEST(ReplayRoundTrip, AGeometricRunReplayedGeometricDecidesAlike) {
  TempDir dir;
  Config config = roundTripConfig("geometric");
  // A moving face, so the recorded head keeps turning.
  config.sim.target.motion = SimMotion::Circle;
  config.sim.target.width_mm = 300;
  config.sim.target.speed_mm_s = 150;
  auto rig = sim::makeSimulatedRig(config);
  const std::string folder = record(config, *rig, dir.path(), 60);
  const auto recording = rig::Recording::open(folder);
  const app::ReplayResult replay = app::replayRecording(config, folder);
  std::vector<std::pair<std::size_t, record::Decision>> replayed;
  for (const auto& f : replay.frames)
    replayed.emplace_back(f.index, record::decisionOf(f.annotations));
  const record::ReplayReport report = record::compareDecisions(recording->frames(), replayed);
  const record::ReportSummary& s = report.summary;
  EXPECT_EQ(s.replayed, 60u);
  // The recorded head turned to the face (commands), and the replay, from the same images and
  // the same starting pose, commands too; both find the face on the same frames.
  EXPECT_GT(s.recorded.commands, 0u);
  EXPECT_GT(s.replay.commands, 0u);
  EXPECT_EQ(s.recorded.modes, "geometric");
  EXPECT_EQ(s.replay.modes, "geometric");
  for (int eye = 0; eye < 2; ++eye) {
    EXPECT_GT(s.faces_both[eye], 30u) << eye;
    ASSERT_TRUE(s.face_mean_px[eye]);
    EXPECT_LT(*s.face_mean_px[eye], 1.5) << eye << "\n" << record::formatReport(report, false);
  }
}

}  // namespace
}  // namespace vergence::testing

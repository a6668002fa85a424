// Real capture through OpenCV on a video file: frames flow on the reader thread and the file
// loops; a source that is not there is reported by name and retried, and is picked up once
// it appears; the stereo pair reports its skew and which eye is down.
#include "vergence/build_paths.hpp"
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "vergence/rig/clock.hpp"
#include "vergence/rig/opencv_camera.hpp"
#include "vergence/rig/opencv_stereo_camera.hpp"

namespace vergence::rig {
namespace {

const std::string kVideo = std::string(VERGENCE_TEST_DATA_DIR) + "/Megamind.avi";

// Waits (on the wall clock, the only one a real source has) until `done` or a generous limit.
template <typename Predicate>
bool eventually(Predicate done, double limit_s = 20) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(limit_s);
  while (std::chrono::steady_clock::now() < end) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return done();
}

TEST(CaptureOpenCv, SourcesAreClassifiedAsTheContractSays) {
  EXPECT_EQ(classifySource("0"), SourceKind::DeviceIndex);
  EXPECT_EQ(classifySource("/dev/video2"), SourceKind::DevicePath);
  EXPECT_EQ(classifySource("http://10.0.0.5:8080/video"), SourceKind::Url);
  EXPECT_EQ(classifySource("rtsp://cam/stream"), SourceKind::Url);
  EXPECT_EQ(classifySource(kVideo), SourceKind::File);
}

TEST(CaptureOpenCv, AVideoFilePlaysLoopsAndIsTimestamped) {
  SteadyClock clock;
  // Played fast so that the whole clip goes by, and round again, in a second or two.
  OpenCvCamera camera({kVideo, 640, 480, 400, {}}, clock);
  std::uint64_t last = 0;
  double last_time = -1;
  int frames = 0;
  const auto start_count = [&] {
    auto frame = camera.newerThan(last, 2.0);
    if (!frame) return false;
    EXPECT_GT(frame->sequence, last);
    EXPECT_GE(frame->timestamp_s, last_time);
    EXPECT_FALSE(frame->image.empty());
    EXPECT_EQ(frame->image.type(), CV_8UC3);
    last = frame->sequence;
    last_time = frame->timestamp_s;
    return ++frames >= 40;
  };
  ASSERT_TRUE(eventually(start_count));
  const CameraState state = camera.state();
  EXPECT_TRUE(state.ok) << state.error;
  EXPECT_GT(state.fps, 0);
  // The clip is a few hundred frames; played at 400 fps it has looped within a few seconds.
  cv::VideoCapture probe(kVideo);
  const double clip_frames = probe.get(cv::CAP_PROP_FRAME_COUNT);
  ASSERT_GT(clip_frames, 0);
  EXPECT_TRUE(eventually([&] { return camera.state().frames > clip_frames + 5; }, 30));
  EXPECT_TRUE(camera.state().ok);
}

// OpenCV gives no exposure stamp: a frame is its arrival minus the latency the head was told
// (configured, then set at run time), and says how sure that is.
TEST(CaptureOpenCv, FramesAreStampedOnArrivalMinusTheConfiguredOrSetLatency) {
  SteadyClock clock;
  OpenCvCamera camera({kVideo, 640, 480, 100, 0.08}, clock);
  auto frame = camera.newerThan(0, 5.0);
  ASSERT_TRUE(frame);
  EXPECT_EQ(frame->timestamp_source, TimestampSource::Arrival);
  EXPECT_NEAR(frame->timestamp_s, frame->arrival_s - 0.08, 1e-9);
  EXPECT_DOUBLE_EQ(frame->timing_uncertainty_s, kKnownLatencyUncertaintyS);
  CameraState state = camera.state();
  EXPECT_EQ(state.latency_origin, LatencyOrigin::Configured);
  EXPECT_DOUBLE_EQ(*state.latency_s, 0.08);
  EXPECT_EQ(state.timestamp_source, TimestampSource::Arrival);

  camera.setLatencyS(0.2);
  // Frames published from now on use it; one already waiting may still carry the old one.
  std::uint64_t last = frame->sequence;
  for (int i = 0; i < 3; ++i) {
    frame = camera.newerThan(last, 5.0);
    ASSERT_TRUE(frame);
    last = frame->sequence;
  }
  EXPECT_NEAR(frame->timestamp_s, frame->arrival_s - 0.2, 1e-9);
  EXPECT_EQ(camera.state().latency_origin, LatencyOrigin::Measured);

  camera.setLatencyS(std::nullopt);  // forgotten: the configured one again
  EXPECT_EQ(camera.state().latency_origin, LatencyOrigin::Configured);
  EXPECT_THROW(camera.setLatencyS(-0.1), std::invalid_argument);
}

TEST(CaptureOpenCv, AnUnknownLatencyLeavesTheArrivalAndALargeUncertainty) {
  SteadyClock clock;
  OpenCvCamera camera({kVideo, 640, 480, 100, {}}, clock);
  const auto frame = camera.newerThan(0, 5.0);
  ASSERT_TRUE(frame);
  EXPECT_DOUBLE_EQ(frame->timestamp_s, frame->arrival_s);
  EXPECT_DOUBLE_EQ(frame->timing_uncertainty_s, kUnknownArrivalLatencyUncertaintyS);
  const CameraState state = camera.state();
  EXPECT_EQ(state.latency_origin, LatencyOrigin::Unknown);
  EXPECT_FALSE(state.latency_s);
  EXPECT_FALSE(state.timestamp_detail.empty());
}

TEST(CaptureOpenCv, AMissingSourceIsNamedRetriedAndPickedUpWhenItAppears) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("vergence-capture-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path later = dir / "later.avi";
  fs::remove(later);
  SteadyClock clock;
  OpenCvCamera camera({later.string(), 640, 480, 60, {}}, clock, {0.05, 0.2});
  EXPECT_FALSE(camera.newerThan(0, 0.3));
  const CameraState down = camera.state();
  EXPECT_FALSE(down.ok);
  EXPECT_NE(down.error.find(later.string()), std::string::npos) << down.error;
  EXPECT_TRUE(eventually([&] { return camera.state().reopen_attempts >= 2; }));
  fs::copy_file(kVideo, later);
  EXPECT_TRUE(eventually([&] { return camera.newerThan(0, 0.5).has_value(); }));
  EXPECT_TRUE(camera.state().ok);
  fs::remove_all(dir);
}

TEST(CaptureOpenCv, StereoPairReportsSkewAndWhichEyeIsDown) {
  SteadyClock clock;
  CamerasConfig config;
  config.left = kVideo;
  config.right = kVideo;
  config.fps = 60;
  const double opened_at = clock.now();
  OpenCvStereoCamera pair(config, clock, {0.05, 0.2});
  std::optional<StereoFrame> frame;
  ASSERT_TRUE(eventually([&] { return (frame = pair.next(0.5)).has_value(); }));
  // The skew reported is the pair's own, from capture times on the rig's clock. (How small it
  // is depends on the machine's load: bench material, not a test.)
  const double taken_at = clock.now();
  for (const Frame* eye : {&frame->left, &frame->right}) {
    EXPECT_GE(eye->timestamp_s, opened_at);
    EXPECT_LE(eye->timestamp_s, taken_at);
  }
  EXPECT_EQ(frame->skewS(), frame->right.timestamp_s - frame->left.timestamp_s);
  EXPECT_EQ(pair.status().last_skew_s, frame->skewS());
  auto next = pair.next(1.0);
  ASSERT_TRUE(next);
  EXPECT_GT(next->left.sequence, frame->left.sequence);
  EXPECT_GT(next->right.sequence, frame->right.sequence);

  config.right = "/nonexistent/right-eye.avi";
  OpenCvStereoCamera broken(config, clock, {0.05, 0.2});
  EXPECT_FALSE(broken.next(0.3));
  const StereoCameraStatus status = broken.status();
  EXPECT_FALSE(status.right.ok);
  EXPECT_NE(status.right.error.find("right-eye.avi"), std::string::npos);
  EXPECT_FALSE(status.simulated);
}

}  // namespace
}  // namespace vergence::rig

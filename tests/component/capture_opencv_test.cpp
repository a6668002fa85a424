// Real capture through OpenCV: a video file as a camera, newest frame wins, failures reported
// and a source that appears later is picked up without restarting anything.
#include <chrono>
#include <filesystem>
#include <thread>

#include <gtest/gtest.h>

#include "vergence/rig/clock.hpp"
#include "vergence/rig/opencv_camera.hpp"
#include "vergence/rig/opencv_stereo_camera.hpp"

using namespace vergence;
using namespace vergence::rig;

namespace {
const std::string kVideo = std::string(VERGENCE_TEST_DATA_DIR) + "/Megamind.avi";
const BackoffPolicy kFastBackoff{0.02, 0.1};
}  // namespace

TEST(Capture, SourcesAreClassifiedAsTheContractLists) {
  EXPECT_EQ(classifySource("0"), SourceKind::DeviceIndex);
  EXPECT_EQ(classifySource("12"), SourceKind::DeviceIndex);
  EXPECT_EQ(classifySource("/dev/video0"), SourceKind::DevicePath);
  EXPECT_EQ(classifySource("http://192.0.2.1/video.mjpg"), SourceKind::Url);
  EXPECT_EQ(classifySource("rtsp://cam/stream"), SourceKind::Url);
  EXPECT_EQ(classifySource("clips/face.avi"), SourceKind::File);
}

TEST(Capture, VideoFileFramesArriveAtTheConfiguredSizeWithTimestamps) {
  SteadyClock clock;
  OpenCvCamera camera({kVideo, 320, 240, 60}, clock, kFastBackoff);
  auto first = camera.newerThan(0, 10.0);
  ASSERT_TRUE(first) << camera.state().error;
  EXPECT_EQ(first->image.cols, 320);
  EXPECT_EQ(first->image.rows, 240);
  EXPECT_EQ(first->image.type(), CV_8UC3);
  auto second = camera.newerThan(first->sequence, 10.0);
  ASSERT_TRUE(second);
  EXPECT_GT(second->sequence, first->sequence);
  EXPECT_GT(second->timestamp_s, first->timestamp_s);
  EXPECT_TRUE(camera.state().ok);
}

TEST(Capture, ASlowConsumerGetsTheNewestFrameAndDropsAreCounted) {
  SteadyClock clock;
  OpenCvCamera camera({kVideo, 160, 120, 100}, clock, kFastBackoff);
  auto first = camera.newerThan(0, 10.0);
  ASSERT_TRUE(first);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  auto later = camera.newerThan(first->sequence, 10.0);
  ASSERT_TRUE(later);
  // Frames came in while nobody took them: the consumer skips to the newest.
  EXPECT_GT(later->sequence, first->sequence + 1);
  EXPECT_GT(camera.state().dropped, 0u);
}

TEST(Capture, AMissingSourceIsReportedAndPickedUpWhenItAppears) {
  const auto path = std::filesystem::path(testing::TempDir()) / "late-camera.avi";
  std::filesystem::remove(path);
  SteadyClock clock;
  OpenCvCamera camera({path.string(), 160, 120, 30}, clock, kFastBackoff);
  EXPECT_FALSE(camera.newerThan(0, 0.3));
  const CameraState down = camera.state();
  EXPECT_FALSE(down.ok);
  EXPECT_NE(down.error.find(path.string()), std::string::npos) << down.error;
  EXPECT_NE(down.error.find("no such file"), std::string::npos) << down.error;
  EXPECT_GT(down.reopen_attempts, 0);

  std::filesystem::copy_file(kVideo, path);
  auto frame = camera.newerThan(0, 10.0);
  ASSERT_TRUE(frame) << camera.state().error;
  EXPECT_TRUE(camera.state().ok);
  std::filesystem::remove(path);
}

TEST(Capture, StereoPairReportsBothEyesAndTheirSkew) {
  SteadyClock clock;
  CamerasConfig config;
  config.left = kVideo;
  config.right = kVideo;
  config.width = 320;
  config.height = 240;
  config.fps = 30;
  OpenCvStereoCamera pair(config, clock, kFastBackoff);
  auto a = pair.next(10.0);
  ASSERT_TRUE(a);
  auto b = pair.next(10.0);
  ASSERT_TRUE(b);
  EXPECT_GT(b->left.sequence, a->left.sequence);
  EXPECT_GT(b->right.sequence, a->right.sequence);
  const StereoCameraStatus status = pair.status();
  EXPECT_TRUE(status.left.ok && status.right.ok);
  EXPECT_FALSE(status.simulated);
  EXPECT_LT(std::abs(status.last_skew_s), 1.0);
}

TEST(Capture, AStereoPairWithADeadEyeTimesOutInsteadOfHanging) {
  SteadyClock clock;
  CamerasConfig config;
  config.left = kVideo;
  config.right = "/nonexistent/right.avi";
  OpenCvStereoCamera pair(config, clock, kFastBackoff);
  EXPECT_FALSE(pair.next(0.5));
  const StereoCameraStatus status = pair.status();
  EXPECT_FALSE(status.right.ok);
  EXPECT_NE(status.right.error.find("/nonexistent/right.avi"), std::string::npos);
}

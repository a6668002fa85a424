// The V4L2 reader on the nodes this machine has (no camera, no v4l2loopback): device sources
// are given to it; a node that is not a camera (/dev/null, a regular file) is refused by
// name; a device that is not there is reported and retried, never a crash; its descriptors are
// closed on every retry and at the end, and a stop is prompt. What a real camera's frames do
// is tested through the pure parts (v4l2_format, v4l2_stamp, v4l2_frame_decoder).
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "vergence/rig/camera_source.hpp"
#include "vergence/rig/clock.hpp"
#include "vergence/rig/mjpeg_http_camera.hpp"
#include "vergence/rig/opencv_camera.hpp"
#include "vergence/rig/v4l2_camera.hpp"

namespace vergence::rig {
namespace {

namespace fs = std::filesystem;

template <typename Predicate>
bool eventually(Predicate done, double limit_s = 20) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(limit_s);
  while (std::chrono::steady_clock::now() < end) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return done();
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

std::size_t openDescriptors() {
  std::size_t count = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator("/proc/self/fd")) ++count;
  return count;
}

constexpr BackoffPolicy kQuickRetries{0.02, 0.05};

TEST(CaptureV4l2, DeviceIndicesAndPathsGoToTheV4l2ReaderTheRestStays) {
  EXPECT_EQ(v4l2DevicePath("0"), "/dev/video0");
  EXPECT_EQ(v4l2DevicePath("12"), "/dev/video12");
  EXPECT_EQ(v4l2DevicePath("/dev/v4l/by-id/usb-cam-video-index0"),
            "/dev/v4l/by-id/usb-cam-video-index0");
  SteadyClock clock;
  for (const std::string source : {"97", "/dev/video97"}) {
    auto camera = makeCameraSource({source, 64, 48, 30, {}}, clock, kQuickRetries);
    EXPECT_NE(dynamic_cast<V4L2Camera*>(camera.get()), nullptr) << source;
  }
  auto file = makeCameraSource({"/nonexistent/clip.avi", 64, 48, 30, {}}, clock, kQuickRetries);
  EXPECT_NE(dynamic_cast<OpenCvCamera*>(file.get()), nullptr);
  auto rtsp = makeCameraSource({"rtsp://127.0.0.1:1/none", 64, 48, 30, {}}, clock, kQuickRetries);
  EXPECT_NE(dynamic_cast<OpenCvCamera*>(rtsp.get()), nullptr);
  auto http =
      makeCameraSource({"http://127.0.0.1:1/video.mjpg", 64, 48, 30, {}}, clock, kQuickRetries);
  EXPECT_NE(dynamic_cast<MjpegHttpCamera*>(http.get()), nullptr);
}

TEST(CaptureV4l2, DevNullIsRefusedByNameAsNotACaptureDevice) {
  SteadyClock clock;
  auto camera = makeCameraSource({"/dev/null", 64, 48, 30, {}}, clock, kQuickRetries);
  ASSERT_TRUE(eventually([&] { return camera->state().reopen_attempts >= 2; }));
  const CameraState state = camera->state();
  EXPECT_FALSE(state.ok);
  EXPECT_TRUE(contains(state.error, "/dev/null")) << state.error;
  EXPECT_TRUE(contains(state.error, "not a V4L2 capture device")) << state.error;
  // A character device that answers no V4L2 ioctl: QUERYCAP says so.
  EXPECT_TRUE(contains(state.error, "VIDIOC_QUERYCAP")) << state.error;
  EXPECT_EQ(state.thread_failures, 0u) << state.last_failure;
  EXPECT_FALSE(camera->newerThan(0, 0.05));
}

TEST(CaptureV4l2, ARegularFileIsRefusedByNameAsNotACaptureDevice) {
  const fs::path file =
      fs::temp_directory_path() / ("vergence-v4l2-" + std::to_string(::getpid()) + ".bin");
  std::ofstream(file) << "not a camera";
  SteadyClock clock;
  {
    V4L2Camera camera({file.string(), 64, 48, 30, {}}, clock, kQuickRetries);
    ASSERT_TRUE(eventually([&] { return camera.state().reopen_attempts >= 1; }));
    const CameraState state = camera.state();
    EXPECT_FALSE(state.ok);
    EXPECT_TRUE(contains(state.error, file.string())) << state.error;
    EXPECT_TRUE(contains(state.error, "not a V4L2 capture device (not a character device)"))
        << state.error;
  }
  fs::remove(file);
}

TEST(CaptureV4l2, AMissingDeviceIsReportedAndRetriedNotACrash) {
  ASSERT_FALSE(fs::exists("/dev/video97")) << "this test needs /dev/video97 not to exist";
  SteadyClock clock;
  // By index, as a configuration says "97": the state names the node it tried.
  auto camera = makeCameraSource({"97", 64, 48, 30, 0.05}, clock, kQuickRetries);
  EXPECT_FALSE(camera->newerThan(0, 0.2));
  ASSERT_TRUE(eventually([&] { return camera->state().reopen_attempts >= 3; }));
  const CameraState state = camera->state();
  EXPECT_FALSE(state.ok);
  EXPECT_EQ(state.source, "97");
  EXPECT_TRUE(contains(state.error, "/dev/video97: no such device")) << state.error;
  EXPECT_EQ(state.frames, 0u);
  EXPECT_EQ(state.thread_failures, 0u) << state.last_failure;
  // The configured latency is reported before any frame, as the other readers do.
  ASSERT_TRUE(state.latency_s);
  EXPECT_DOUBLE_EQ(*state.latency_s, 0.05);
  EXPECT_EQ(state.latency_origin, LatencyOrigin::Configured);
}

TEST(CaptureV4l2, RetriesCloseWhatTheyOpenedAndAStopIsPrompt) {
  SteadyClock clock;
  const std::size_t before = openDescriptors();
  auto camera = std::make_unique<V4L2Camera>(CameraRequest{"/dev/null", 64, 48, 30, {}}, clock,
                                             kQuickRetries);
  ASSERT_TRUE(eventually([&] { return camera->state().reopen_attempts >= 10; }));
  // Ten opens of /dev/null and no descriptor left behind (between attempts the reader holds none).
  EXPECT_TRUE(eventually([&] { return openDescriptors() == before; }, 2))
      << openDescriptors() << " vs " << before;
  camera.reset();
  EXPECT_EQ(openDescriptors(), before);

  // A long backoff does not hold up a stop: the wait is cut short.
  auto waiting = std::make_unique<V4L2Camera>(CameraRequest{"/dev/video97", 64, 48, 30, {}}, clock,
                                              BackoffPolicy{5.0, 5.0});
  ASSERT_TRUE(eventually([&] { return waiting->state().reopen_attempts >= 1; }));
  const auto start = std::chrono::steady_clock::now();
  waiting.reset();
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 1.0);
}

}  // namespace
}  // namespace vergence::rig

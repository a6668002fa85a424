// Which reader each camera source gets, and which sources a build without OpenCV's videoio (the
// lean container image) refuses at start, naming the key: decided by pure functions, so this
// build (with videoio) tests the lean build's answers too.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "vergence/rig/camera_source.hpp"
#include "vergence/rig/videoio_support.hpp"

namespace vergence::rig {
namespace {

using ::testing::HasSubstr;

TEST(CameraReader, DevicesAndHttpMjpegHaveReadersOfTheirOwn) {
  EXPECT_EQ(cameraReaderFor("0"), CameraReader::V4L2);
  EXPECT_EQ(cameraReaderFor("/dev/video2"), CameraReader::V4L2);
  EXPECT_EQ(cameraReaderFor("/dev/v4l/by-path/pci-0000:00:14.0-usb-0:1:1.0-video-index0"),
            CameraReader::V4L2);
  EXPECT_EQ(cameraReaderFor("http://10.0.0.5:8081/?action=stream"), CameraReader::MjpegHttp);
  EXPECT_EQ(cameraReaderFor("HTTP://cam/video.mjpg"), CameraReader::MjpegHttp);
  EXPECT_EQ(cameraReaderFor("rtsp://cam/stream1"), CameraReader::OpenCvVideoio);
  EXPECT_EQ(cameraReaderFor("https://cam/video.mjpg"), CameraReader::OpenCvVideoio);
  EXPECT_EQ(cameraReaderFor("clip.avi"), CameraReader::OpenCvVideoio);
  EXPECT_EQ(cameraReaderFor("/srv/footage/left.mp4"), CameraReader::OpenCvVideoio);
}

TEST(CameraReader, WithoutVideoioFilesAndStreamsAreRefusedNamingTheKey) {
  for (const char* source : {"rtsp://cam/stream1", "https://cam/video.mjpg", "clip.avi"}) {
    const auto refusal = videoioRefusal("cameras.right", source, /*videoio_built=*/false);
    ASSERT_TRUE(refusal) << source;
    EXPECT_THAT(*refusal, HasSubstr("cameras.right: \"" + std::string(source) + "\""));
    EXPECT_THAT(*refusal, HasSubstr("this build has no videoio"));
    EXPECT_THAT(*refusal, HasSubstr("VERGENCE_WITH_VIDEOIO=OFF"));
    EXPECT_FALSE(videoioRefusal("cameras.right", source, /*videoio_built=*/true)) << source;
  }
}

TEST(CameraReader, WithoutVideoioDevicesMjpegSimAndReplaysStillWork) {
  for (const char* source : {"0", "/dev/video0", "http://cam:8080/stream/left.mjpg", "sim",
                             "replay:/var/lib/vergence/recordings/2024-01-01T00-00-00"}) {
    EXPECT_FALSE(videoioRefusal("cameras.left", source, false)) << source;
    EXPECT_FALSE(videoioRefusal("cameras.left", source, true)) << source;
  }
}

TEST(CameraReader, TheTestSuitesBuildHasVideoio) {
  // CMakeLists.txt refuses to build the tests without it: they read video files as cameras.
  EXPECT_TRUE(videoioBuilt());
}

}  // namespace
}  // namespace vergence::rig

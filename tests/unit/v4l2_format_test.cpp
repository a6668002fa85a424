// What a V4L2 device is asked for and what its answers mean: MJPEG before YUYV among what the
// driver lists, nodes that do not capture refused with the reason, a granted format that
// cannot be decoded named, the frame interval for a rate.
#include "vergence/rig/v4l2_format.hpp"

#include <gtest/gtest.h>
#include <linux/videodev2.h>

#include <limits>

using namespace vergence::rig;

namespace {
constexpr std::uint32_t kH264 = V4L2_PIX_FMT_H264;
constexpr std::uint32_t kNv12 = V4L2_PIX_FMT_NV12;
}  // namespace

TEST(V4l2Format, FourccsAreNamedAsV4l2CtlNamesThem) {
  EXPECT_EQ(fourccName(V4L2_PIX_FMT_MJPEG), "MJPG");
  EXPECT_EQ(fourccName(V4L2_PIX_FMT_YUYV), "YUYV");
  EXPECT_EQ(fourccName(V4L2_PIX_FMT_Y16), "Y16");  // "Y16 " without its padding
  EXPECT_EQ(fourccName(0), "0x00000000");
}

TEST(V4l2Format, MjpegIsPreferredThenYuyvAmongWhatTheDriverLists) {
  // A typical UVC webcam lists YUYV first; MJPEG is still asked for first.
  EXPECT_EQ(pixelFormatsToTry({V4L2_PIX_FMT_YUYV, V4L2_PIX_FMT_MJPEG}),
            (std::vector<std::uint32_t>{kFourccMjpeg, kFourccYuyv}));
  EXPECT_EQ(pixelFormatsToTry({V4L2_PIX_FMT_YUYV, kH264}),
            (std::vector<std::uint32_t>{kFourccYuyv}));
  EXPECT_EQ(pixelFormatsToTry({kH264, V4L2_PIX_FMT_JPEG}),
            (std::vector<std::uint32_t>{kFourccJpeg}));
  // Nothing we decode: nothing to ask for, and the device is refused.
  EXPECT_TRUE(pixelFormatsToTry({kH264, kNv12}).empty());
  // A driver that lists nothing is asked for both, best first.
  EXPECT_EQ(pixelFormatsToTry({}), (std::vector<std::uint32_t>{kFourccMjpeg, kFourccYuyv}));
}

TEST(V4l2Format, OnlyAVideoCaptureNodeWithStreamingIsACamera) {
  const std::uint32_t camera = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING;
  EXPECT_FALSE(captureCapabilityProblem(camera, 0));
  EXPECT_FALSE(
      captureCapabilityProblem(camera | V4L2_CAP_DEVICE_CAPS | V4L2_CAP_META_CAPTURE, camera));
  // A UVC camera's metadata node: the physical device captures video, this node does not.
  const auto metadata =
      captureCapabilityProblem(camera | V4L2_CAP_DEVICE_CAPS | V4L2_CAP_META_CAPTURE,
                               V4L2_CAP_META_CAPTURE | V4L2_CAP_STREAMING);
  ASSERT_TRUE(metadata);
  EXPECT_NE(metadata->find("does not capture video"), std::string::npos) << *metadata;
  const auto read_only = captureCapabilityProblem(V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_READWRITE, 0);
  ASSERT_TRUE(read_only);
  EXPECT_NE(read_only->find("streaming"), std::string::npos) << *read_only;
  const auto mplane =
      captureCapabilityProblem(V4L2_CAP_VIDEO_CAPTURE_MPLANE | V4L2_CAP_STREAMING, 0);
  ASSERT_TRUE(mplane);
  EXPECT_NE(mplane->find("multi-planar"), std::string::npos) << *mplane;
  EXPECT_TRUE(captureCapabilityProblem(V4L2_CAP_VIDEO_OUTPUT | V4L2_CAP_STREAMING, 0));
}

TEST(V4l2Format, AGrantedFormatIsUsableOnlyIfItCanBeDecoded) {
  EXPECT_FALSE(grantedFormatProblem({kFourccMjpeg, 640, 480, 0, 614400}));
  EXPECT_FALSE(grantedFormatProblem({kFourccYuyv, 640, 480, 1280, 614400}));
  EXPECT_FALSE(grantedFormatProblem({kFourccYuyv, 640, 480, 1536, 737280}));  // padded rows
  // A driver that swapped the format for one we have no decoder for.
  const auto h264 = grantedFormatProblem({kH264, 640, 480, 0, 0});
  ASSERT_TRUE(h264);
  EXPECT_NE(h264->find("H264"), std::string::npos) << *h264;
  EXPECT_TRUE(grantedFormatProblem({kFourccMjpeg, 0, 480, 0, 0}));
  const auto short_rows = grantedFormatProblem({kFourccYuyv, 640, 480, 640, 307200});
  ASSERT_TRUE(short_rows);
  EXPECT_NE(short_rows->find("640 bytes"), std::string::npos) << *short_rows;
  EXPECT_EQ(describeFormat({kFourccYuyv, 320, 240, 640, 153600}), "320x240 YUYV");
}

TEST(V4l2Format, AWholeRateIsOneOverItsFramesAndOthersToAThousandth) {
  const auto thirty = frameIntervalFor(30);
  ASSERT_TRUE(thirty);
  EXPECT_EQ(thirty->numerator, 1u);
  EXPECT_EQ(thirty->denominator, 30u);
  const auto ntsc = frameIntervalFor(29.97);
  ASSERT_TRUE(ntsc);
  EXPECT_EQ(ntsc->numerator, 1000u);
  EXPECT_EQ(ntsc->denominator, 29970u);
  EXPECT_NEAR(*framesPerSecond(*ntsc), 29.97, 1e-9);
  EXPECT_DOUBLE_EQ(*framesPerSecond({1, 15}), 15.0);
  EXPECT_DOUBLE_EQ(*framesPerSecond({2, 15}), 7.5);
  EXPECT_FALSE(frameIntervalFor(0));
  EXPECT_FALSE(frameIntervalFor(-5));
  EXPECT_FALSE(frameIntervalFor(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_FALSE(framesPerSecond({0, 30}));
  EXPECT_FALSE(framesPerSecond({1, 0}));
}

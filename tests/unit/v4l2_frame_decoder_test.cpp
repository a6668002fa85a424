// A V4L2 buffer's bytes to BGR: YUYV of a known colour is that colour, padded rows and all; a
// JPEG made by the project's encoder decodes; a short YUYV frame and a truncated JPEG are
// refused with the reason, and the decoder goes on with the next frame.
#include "vergence/rig/v4l2_frame_decoder.hpp"

#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "vergence/hub/jpeg_encoder.hpp"

using namespace vergence::rig;

namespace {
// YUYV rows of `width` pixels, the left half one colour and the right half another (BT.601
// limited range, as webcams send), each row padded to `stride` bytes with noise.
std::vector<std::uint8_t> yuyvHalves(int width, int height, int stride,
                                     std::array<std::uint8_t, 3> left_yuv,
                                     std::array<std::uint8_t, 3> right_yuv) {
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(stride) * height, 0xA5);
  for (int row = 0; row < height; ++row) {
    for (int pair = 0; pair < width / 2; ++pair) {
      const auto& yuv = pair < width / 4 ? left_yuv : right_yuv;
      std::uint8_t* p = &bytes[static_cast<std::size_t>(row) * stride + 4 * pair];
      p[0] = yuv[0];
      p[1] = yuv[1];
      p[2] = yuv[0];
      p[3] = yuv[2];
    }
  }
  return bytes;
}

void expectColour(const cv::Mat& image, int row, int col, cv::Vec3b bgr) {
  const cv::Vec3b got = image.at<cv::Vec3b>(row, col);
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(got[c], bgr[c], 3) << "channel " << c << " at " << row << "," << col;
}
}  // namespace

TEST(V4l2FrameDecoder, YuyvOfAKnownColourDecodesToThatColour) {
  // Red is Y 81, U 90, V 240; mid grey Y 126, U = V = 128.
  const GrantedFormat format{kFourccYuyv, 64, 48, 2 * 64, 2 * 64 * 48};
  const auto bytes = yuyvHalves(64, 48, format.bytes_per_line, {81, 90, 240}, {126, 128, 128});
  V4l2FrameDecoder decoder;
  const cv::Mat image = decoder.decode(format, bytes.data(), bytes.size());
  ASSERT_EQ(image.size(), cv::Size(64, 48));
  ASSERT_EQ(image.type(), CV_8UC3);
  expectColour(image, 24, 8, {0, 0, 255});
  expectColour(image, 24, 56, {128, 128, 128});
  expectColour(image, 47, 63, {128, 128, 128});
}

TEST(V4l2FrameDecoder, YuyvRowsPaddedToTheDriversStrideAreReadAtThatStride) {
  // Blue is Y 41, U 240, V 110. The padding bytes must not shift the next row.
  const GrantedFormat format{kFourccYuyv, 40, 30, 96, 96 * 30};
  const auto bytes = yuyvHalves(40, 30, format.bytes_per_line, {41, 240, 110}, {81, 90, 240});
  V4l2FrameDecoder decoder;
  const cv::Mat image = decoder.decode(format, bytes.data(), bytes.size());
  ASSERT_EQ(image.size(), cv::Size(40, 30));
  for (int row : {0, 15, 29}) {
    expectColour(image, row, 2, {255, 0, 0});
    expectColour(image, row, 37, {0, 0, 255});
  }
  // The last row needs its pixels only, not the padding after them.
  const std::size_t without_last_padding = bytes.size() - (96 - 80);
  EXPECT_EQ(decoder.decode(format, bytes.data(), without_last_padding).size(), cv::Size(40, 30));
}

TEST(V4l2FrameDecoder, AShortYuyvFrameIsRefused) {
  const GrantedFormat format{kFourccYuyv, 64, 48, 128, 128 * 48};
  const auto bytes = yuyvHalves(64, 48, 128, {126, 128, 128}, {126, 128, 128});
  V4l2FrameDecoder decoder;
  try {
    decoder.decode(format, bytes.data(), bytes.size() / 2);
    FAIL() << "a half frame was decoded";
  } catch (const FrameDecodeError& e) {
    EXPECT_NE(std::string(e.what()).find("short YUYV frame (3072 of 6144 bytes"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(decoder.decode(format, bytes.data(), 0), FrameDecodeError);
  EXPECT_THROW(decoder.decode(format, nullptr, bytes.size()), FrameDecodeError);
}

TEST(V4l2FrameDecoder, AJpegFromTheProjectsEncoderDecodesAndATruncatedOneIsRefused) {
  cv::Mat picture(96, 128, CV_8UC3, cv::Scalar(30, 160, 220));  // B, G, R
  picture(cv::Rect(0, 0, 64, 96)).setTo(cv::Scalar(200, 40, 90));
  vergence::hub::JpegEncoder encoder;
  const vergence::hub::JpegBytes jpeg = encoder.encode(picture, 92);
  const GrantedFormat format{kFourccMjpeg, 128, 96, 0, 128 * 96 * 2};
  V4l2FrameDecoder decoder;
  const cv::Mat image = decoder.decode(format, jpeg.data(), jpeg.size());
  ASSERT_EQ(image.size(), cv::Size(128, 96));
  const cv::Vec3b left = image.at<cv::Vec3b>(48, 16), right = image.at<cv::Vec3b>(48, 112);
  EXPECT_NEAR(left[0], 200, 8);
  EXPECT_NEAR(left[1], 40, 8);
  EXPECT_NEAR(left[2], 90, 8);
  EXPECT_NEAR(right[0], 30, 8);
  EXPECT_NEAR(right[1], 160, 8);
  EXPECT_NEAR(right[2], 220, 8);
  // A buffer's bytesused may run past the image (UVC pads); what the driver filled is decoded.
  vergence::hub::JpegBytes padded = jpeg;
  padded.resize(jpeg.size() + 512, 0);
  EXPECT_EQ(decoder.decode(format, padded.data(), padded.size()).size(), cv::Size(128, 96));

  // Noise, so the cut falls in the middle of the scan data: a camera unplugged mid-frame.
  cv::Mat noise(96, 128, CV_8UC3);
  cv::randu(noise, 0, 255);
  const vergence::hub::JpegBytes whole = encoder.encode(noise, 90);
  EXPECT_THROW(decoder.decode(format, whole.data(), whole.size() / 2), FrameDecodeError);
  EXPECT_THROW(decoder.decode(format, whole.data(), 3), FrameDecodeError);
  const std::vector<std::uint8_t> not_jpeg(4096, 0x10);
  EXPECT_THROW(decoder.decode(format, not_jpeg.data(), not_jpeg.size()), FrameDecodeError);
  // And the next good frame still decodes.
  EXPECT_EQ(decoder.decode(format, whole.data(), whole.size()).size(), cv::Size(128, 96));
}

TEST(V4l2FrameDecoder, AJpegWithoutItsHuffmanTablesIsToldApart) {
  const cv::Mat picture(48, 64, CV_8UC3, cv::Scalar(90, 120, 150));
  const vergence::hub::JpegBytes jpeg = vergence::hub::JpegEncoder().encode(picture, 90);
  EXPECT_TRUE(jpegHasHuffmanTables(jpeg.data(), jpeg.size()));
  // The same JPEG with its DHT segments cut out, as a UVC camera sends MJPEG.
  std::vector<std::uint8_t> bare(jpeg.begin(), jpeg.begin() + 2);
  std::size_t at = 2;
  while (at + 4 <= jpeg.size() && jpeg[at + 1] != 0xDA) {
    const std::size_t length = static_cast<std::size_t>(jpeg[at + 2]) << 8 | jpeg[at + 3];
    if (jpeg[at + 1] != 0xC4)
      bare.insert(bare.end(), jpeg.begin() + at, jpeg.begin() + at + 2 + length);
    at += 2 + length;
  }
  ASSERT_LT(at, jpeg.size());
  bare.insert(bare.end(), jpeg.begin() + at, jpeg.end());
  ASSERT_LT(bare.size(), jpeg.size());
  EXPECT_FALSE(jpegHasHuffmanTables(bare.data(), bare.size()));
  // libjpeg-turbo still decodes it with the standard tables, as it does a camera's.
  V4l2FrameDecoder decoder;
  const GrantedFormat format{kFourccMjpeg, 64, 48, 0, 0};
  EXPECT_EQ(decoder.decode(format, bare.data(), bare.size()).size(), cv::Size(64, 48));
  EXPECT_FALSE(jpegHasHuffmanTables(jpeg.data(), 3));
  EXPECT_FALSE(jpegHasHuffmanTables(nullptr, 0));
}

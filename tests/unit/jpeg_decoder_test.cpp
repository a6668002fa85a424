// TurboJPEG decoding of camera JPEGs: the image as encoded, and the refusals that keep a bad
// part from reaching the loop (not a JPEG, cut short).
#include "vergence/rig/jpeg_decoder.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <vector>

using namespace vergence::rig;

namespace {
std::vector<std::uint8_t> encoded(const cv::Mat& image) {
  std::vector<std::uint8_t> jpeg;
  cv::imencode(".jpg", image, jpeg, {cv::IMWRITE_JPEG_QUALITY, 95});
  return jpeg;
}
}  // namespace

TEST(JpegDecoder, DecodesToBgrOfTheEncodedSizeAndColours) {
  cv::Mat image(48, 64, CV_8UC3, cv::Scalar(200, 100, 30));  // B, G, R
  image(cv::Rect(0, 0, 32, 48)).setTo(cv::Scalar(10, 220, 120));
  const std::vector<std::uint8_t> jpeg = encoded(image);
  JpegDecoder decoder;
  const cv::Mat decoded = decoder.decode(jpeg.data(), jpeg.size());
  ASSERT_EQ(decoded.size(), cv::Size(64, 48));
  ASSERT_EQ(decoded.type(), CV_8UC3);
  const cv::Vec3b right = decoded.at<cv::Vec3b>(24, 56);
  const cv::Vec3b left = decoded.at<cv::Vec3b>(24, 8);
  EXPECT_NEAR(right[0], 200, 6);
  EXPECT_NEAR(right[1], 100, 6);
  EXPECT_NEAR(right[2], 30, 6);
  EXPECT_NEAR(left[0], 10, 6);
  EXPECT_NEAR(left[1], 220, 6);
  EXPECT_NEAR(left[2], 120, 6);
}

TEST(JpegDecoder, WhatIsNotAWholeJpegIsRefused) {
  JpegDecoder decoder;
  const std::vector<std::uint8_t> html{'<', 'h', 't', 'm', 'l', '>'};
  EXPECT_THROW(decoder.decode(html.data(), html.size()), JpegDecodeError);
  EXPECT_THROW(decoder.decode(nullptr, 0), JpegDecodeError);
  cv::Mat noise(96, 128, CV_8UC3);
  cv::randu(noise, 0, 255);
  std::vector<std::uint8_t> jpeg = encoded(noise);
  jpeg.resize(jpeg.size() / 2);  // unplugged mid-transfer
  EXPECT_THROW(decoder.decode(jpeg.data(), jpeg.size()), JpegDecodeError);
  // The decoder is still good for the next part.
  const std::vector<std::uint8_t> whole = encoded(noise);
  EXPECT_EQ(decoder.decode(whole.data(), whole.size()).size(), cv::Size(128, 96));
}

// ZNCC of synthetic windows, and the central windows' profile along the horizontal shift.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "vergence/vision/central_correlation.hpp"

namespace vergence::vision {
namespace {

// Blurred noise: texture at every scale a face window has, and no repetition.
cv::Mat texture(cv::Size size, unsigned seed) {
  cv::Mat noise(size, CV_8UC1);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
  cv::Mat smooth;
  cv::GaussianBlur(noise, smooth, cv::Size(0, 0), 2.0);
  cv::normalize(smooth, smooth, 0, 255, cv::NORM_MINMAX);
  return smooth;
}

// The image as the other eye would see it with its content `dx` px to the right, `dy` down.
cv::Mat shifted(const cv::Mat& image, double dx, double dy = 0) {
  cv::Mat out;
  const cv::Mat m = (cv::Mat_<double>(2, 3) << 1, 0, dx, 0, 1, dy);
  cv::warpAffine(image, out, m, image.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
  return out;
}

const cv::Point2d kCentre(320, 240);

TEST(Zncc, IdenticalWindowsCorrelateFully) {
  const cv::Mat a = texture({48, 48}, 1);
  EXPECT_NEAR(zncc(a, a), 1.0, 1e-12);
}

TEST(Zncc, BrightnessAndContrastDoNotMatter) {
  const cv::Mat a = texture({48, 48}, 2);
  cv::Mat b;
  a.convertTo(b, CV_8UC1, 0.5, 40);  // half the contrast, brighter: a camera pair's gains
  EXPECT_GT(zncc(a, b), 0.999);
}

TEST(Zncc, InvertedIsMinusOneAndUnrelatedIsNearZero) {
  const cv::Mat a = texture({64, 64}, 3);
  EXPECT_NEAR(zncc(a, 255 - a), -1.0, 1e-9);
  EXPECT_LT(std::abs(zncc(a, texture({64, 64}, 4))), 0.2);
}

TEST(Zncc, AFlatWindowHasNoCorrelation) {
  const cv::Mat a = texture({48, 48}, 5);
  EXPECT_DOUBLE_EQ(zncc(a, cv::Mat(48, 48, CV_8UC1, cv::Scalar(128))), 0.0);
}

TEST(CentralCorrelation, MatchedEyesPeakAtZeroShift) {
  const cv::Mat left = texture({640, 480}, 6);
  const auto c = correlateCentres(left, kCentre, left, kCentre);
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->zncc, 1.0, 1e-5);
  EXPECT_NEAR(c->peak_shift_px, 0.0, 0.05);
  EXPECT_TRUE(c->peak_inside);
}

TEST(CentralCorrelation, TheProfileFindsTheShiftEitherWayBelowAPixel) {
  const cv::Mat left = texture({640, 480}, 7);
  for (double shift : {-60.0, -7.0, -3.5, 2.25, 12.0, 150.0}) {
    const auto c = correlateCentres(left, kCentre, shifted(left, shift), kCentre);
    ASSERT_TRUE(c) << shift;
    EXPECT_NEAR(c->peak_shift_px, shift, 0.2) << shift;
    EXPECT_GT(c->peak, 0.9) << shift;
    EXPECT_TRUE(c->peak_inside) << shift;
    // Off by more than the texture's grain, the windows at zero shift are unlike.
    if (std::abs(shift) > 6) {
      EXPECT_LT(c->zncc, 0.5) << shift;
    }
  }
}

TEST(CentralCorrelation, AtZeroShiftItIsTheZnccOfTheTwoCentralWindows) {
  const cv::Mat left = texture({640, 480}, 8);
  const cv::Mat right = shifted(left, 1.5);
  CentralCorrelationParams params;
  params.vertical_px = 0;
  params.band_coarse_px = 0;  // raw grey levels: equation 2.1 as it stands
  const auto c = correlateCentres(left, kCentre, right, kCentre, params);
  ASSERT_TRUE(c);
  const cv::Rect window(296, 216, 48, 48);
  EXPECT_NEAR(c->zncc, zncc(left(window), right(window)), 1e-4);
  EXPECT_LT(c->zncc, 0.99);  // a pixel and a half apart is not a match
}

// Shading across the scene (a near face's cheeks and brow) plus fine texture: windows 100 px
// apart share the shading's slope, and raw grey levels call them alike. The band does not.
TEST(CentralCorrelation, ShadingAloneDoesNotMakeDistantWindowsAlike) {
  cv::Mat ramp(480, 640, CV_32F);
  for (int y = 0; y < ramp.rows; ++y)
    for (int x = 0; x < ramp.cols; ++x) ramp.at<float>(y, x) = 0.35f * x + 0.3f * y;
  cv::Mat fine;
  texture({640, 480}, 12).convertTo(fine, CV_32F, 12.0 / 255.0);
  cv::Mat left;
  cv::Mat(ramp + fine).convertTo(left, CV_8UC1);
  const cv::Mat right = shifted(left, -100);
  CentralCorrelationParams raw;
  raw.band_coarse_px = 0;
  const auto unfiltered = correlateCentres(left, kCentre, right, kCentre, raw);
  const auto band = correlateCentres(left, kCentre, right, kCentre);
  ASSERT_TRUE(unfiltered && band);
  EXPECT_GT(unfiltered->zncc, 0.7);
  EXPECT_LT(std::abs(band->zncc), 0.3);
  EXPECT_NEAR(band->peak_shift_px, -100, 0.3);
}

TEST(CentralCorrelation, AVerticalOffsetBetweenTheEyesIsNotDissimilarity) {
  const cv::Mat left = texture({640, 480}, 9);
  const auto c = correlateCentres(left, kCentre, shifted(left, 0, 3), kCentre);
  ASSERT_TRUE(c);
  EXPECT_GT(c->zncc, 0.99);
  EXPECT_NEAR(c->peak_shift_px, 0, 0.1);
}

TEST(CentralCorrelation, AShiftBeyondTheSearchIsNotAPeakInside) {
  const cv::Mat left = texture({640, 480}, 10);
  CentralCorrelationParams params;
  params.max_shift_px = 20;
  const auto c = correlateCentres(left, kCentre, shifted(left, 60), kCentre, params);
  ASSERT_TRUE(c);
  EXPECT_TRUE(!c->peak_inside || c->peak < 0.5) << c->peak_shift_px << " " << c->peak;
}

TEST(CentralCorrelation, AFlatCentreHasNothingToCorrelate) {
  const cv::Mat flat(480, 640, CV_8UC1, cv::Scalar(90));
  EXPECT_FALSE(correlateCentres(flat, kCentre, texture({640, 480}, 11), kCentre));
}

}  // namespace
}  // namespace vergence::vision

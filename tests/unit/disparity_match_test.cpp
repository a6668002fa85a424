// Sub-pixel patch correlation between the eyes: known sub-pixel shifts are recovered.
#include "vergence/build_paths.hpp"
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "vergence/vision/subpixel_match.hpp"

namespace vergence::vision {
namespace {

cv::Mat frameWithHead(cv::Point2d at, double scale = 1.0) {
  cv::Mat image = cv::imread(std::string(VERGENCE_TEST_DATA_DIR) + "/astronaut-head.png",
                             cv::IMREAD_GRAYSCALE);
  EXPECT_FALSE(image.empty());
  cv::Mat frame(480, 640, CV_8UC1, cv::Scalar(100));
  // Continuous coordinates: image point u lands at u * scale + at (OpenCV's centre shift).
  const cv::Matx23d m(scale, 0, at.x + 0.5 * scale - 0.5, 0, scale, at.y + 0.5 * scale - 0.5);
  cv::warpAffine(image, frame, m, frame.size(), cv::INTER_CUBIC, cv::BORDER_TRANSPARENT);
  return frame;
}

TEST(SubpixelMatch, ParabolaVertex) {
  EXPECT_DOUBLE_EQ(parabolicPeakOffset(1, 2, 1), 0.0);
  EXPECT_NEAR(parabolicPeakOffset(0.5, 1.0, 0.9), 0.3, 0.1);
  EXPECT_LT(parabolicPeakOffset(0.9, 1.0, 0.5), 0);
  EXPECT_DOUBLE_EQ(parabolicPeakOffset(1, 0, 1), 0.0);  // a minimum: no refinement
}

class SubpixelShift : public ::testing::TestWithParam<double> {};

TEST_P(SubpixelShift, RecoversTheShiftBelowATenthOfAPixel) {
  const double shift = GetParam();
  const cv::Mat left = frameWithHead({200, 120});
  const cv::Mat right = frameWithHead({200 - 37.0 + shift, 120.25});
  // The face box in the left frame: the cascade's (43,52,100,100) in the photo.
  const cv::Rect2d left_box(243, 172, 100, 100);
  // The right eye's box is off by the detector's jitter: a few pixels.
  const cv::Point2d guess(243 + 50 - 37 + 3, 172 + 50 - 2);
  const auto match = matchFacePatch(left, left_box, right, guess);
  ASSERT_TRUE(match);
  EXPECT_NEAR(match->offset.x, -37 + shift, 0.1);
  EXPECT_NEAR(match->offset.y, 0.25, 0.1);
  EXPECT_GT(match->score, 0.9);
}

INSTANTIATE_TEST_SUITE_P(Shifts, SubpixelShift, ::testing::Values(0.0, 0.2, 0.45, 0.7, -0.3));

TEST(SubpixelMatch, LargeFacesAreMatchedWithTheirCentreOnly) {
  const cv::Mat left = frameWithHead({100, 0}, 2.0);
  const cv::Mat right = frameWithHead({100 - 20.3, 0}, 2.0);
  const cv::Rect2d left_box(100 + 86, 104, 200, 200);
  const auto match = matchFacePatch(left, left_box, right, {100 + 186 - 20 + 4, 204});
  ASSERT_TRUE(match);
  EXPECT_NEAR(match->offset.x, -20.3, 0.15);
}

TEST(SubpixelMatch, NoMatchWhereTheFaceIsNot) {
  const cv::Mat left = frameWithHead({200, 120});
  const cv::Mat right(480, 640, CV_8UC1, cv::Scalar(100));
  cv::Mat noise(480, 640, CV_8UC1);
  cv::randu(noise, 0, 255);
  EXPECT_FALSE(matchFacePatch(left, {243, 172, 100, 100}, noise, {300, 220}));
}

TEST(SubpixelMatch, SearchLeavingTheImageIsRefused) {
  const cv::Mat left = frameWithHead({200, 120});
  EXPECT_FALSE(matchFacePatch(left, {243, 172, 100, 100}, left, {5, 220}));
}

// The same face at another place and 8 % larger (the other eye's view and detector scale step)
// looks alike; noise does not; a box over the image's edge has no figure.
TEST(FaceBoxLikeness, OneFaceTwiceLooksAlikeAndNoiseDoesNot) {
  const cv::Mat left = frameWithHead({200, 120});
  const cv::Mat right = frameWithHead({150, 118}, 1.08);
  const auto alike = faceBoxLikeness(left, {243, 172, 100, 100}, right, {196, 174, 108, 108});
  ASSERT_TRUE(alike);
  EXPECT_GT(*alike, 0.8);
  cv::Mat noise(480, 640, CV_8UC1);
  cv::randu(noise, 0, 255);
  const auto unlike = faceBoxLikeness(left, {243, 172, 100, 100}, noise, {196, 174, 108, 108});
  ASSERT_TRUE(unlike);
  EXPECT_LT(*unlike, 0.5);
  EXPECT_FALSE(faceBoxLikeness(left, {243, 172, 100, 100}, right, {590, 174, 108, 108}));
}

}  // namespace
}  // namespace vergence::vision

// Procedure 2 on real photographs: OpenCV's 9x6 stereo sample pairs (tests/data/stereo-chessboard,
// eight pairs). Each eye gets its own model with a sub-pixel fit; too few boards is refused
// saying how many were found; unusable images are reported and left out.
#include <gtest/gtest.h>

#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "vergence/build_paths.hpp"
#include "vergence/calibration/chessboard_intrinsics.hpp"

namespace vergence::calibration {
namespace {

const ChessboardPattern kPattern{9, 6, 25.0};
constexpr int kPairs = 8;

std::vector<ChessboardImage> eyeImages(const std::string& eye, int count = kPairs) {
  std::vector<ChessboardImage> images;
  for (int i = 1; i <= count; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "%s%02d.jpg", eye.c_str(), i);
    const std::string path = std::string(VERGENCE_TEST_DATA_DIR) + "/stereo-chessboard/" + name;
    cv::Mat grey = cv::imread(path, cv::IMREAD_GRAYSCALE);
    EXPECT_FALSE(grey.empty()) << path;
    images.push_back({name, grey});
  }
  return images;
}

// Both eyes fitted once for the suite (each fit reads and searches eight photos).
class CalibrationChessboard : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    left_ = new ChessboardIntrinsics(calibrateFromChessboards(eyeImages("left"), kPattern));
    right_ = new ChessboardIntrinsics(calibrateFromChessboards(eyeImages("right"), kPattern));
  }
  static void TearDownTestSuite() {
    delete left_;
    delete right_;
  }
  static ChessboardIntrinsics* left_;
  static ChessboardIntrinsics* right_;
};
ChessboardIntrinsics* CalibrationChessboard::left_ = nullptr;
ChessboardIntrinsics* CalibrationChessboard::right_ = nullptr;

TEST_F(CalibrationChessboard, EachEyeFitsWithinHalfAPixel) {
  // The bound: cornerSubPix on these 640x480 JPEGs finds corners to about 0.2-0.3 px (measured:
  // left 0.23, right 0.39 px RMS), while the same boards fitted without k1 k2 leave 1.7 px (the
  // lens's barrel is strong), and a mis-numbered board or a wrong square size far more.
  for (const ChessboardIntrinsics* eye : {left_, right_}) {
    EXPECT_LT(eye->rms_px, 0.5);
    EXPECT_EQ(eye->boards_used, kPairs);
    EXPECT_EQ(eye->image_size, cv::Size(640, 480));
    for (const ChessboardView& view : eye->views) {
      EXPECT_TRUE(view.used) << view.name << ": " << view.reason;
      EXPECT_GT(view.rms_px, 0) << view.name;
    }
    // Square pixels, a focal length known to a fraction of a percent, a barrel lens.
    EXPECT_NEAR(eye->camera.fx / eye->camera.fy, 1.0, 0.01);
    EXPECT_LT(eye->deviation.fx, 0.01 * eye->camera.fx);
    EXPECT_GT(eye->deviation.fx, 0);
    EXPECT_LT(eye->camera.distortion[0], -0.1);
    // k3 and the tangential terms are held at zero.
    ASSERT_EQ(eye->camera.distortion.size(), 5u);
    EXPECT_EQ(eye->camera.distortion[2], 0);
    EXPECT_EQ(eye->camera.distortion[3], 0);
    EXPECT_EQ(eye->camera.distortion[4], 0);
  }
}

TEST_F(CalibrationChessboard, LeftAndRightGetTheirOwnModels) {
  // The two webcams' principal points differ by about 12 px each way, far beyond three
  // standard deviations of the two fits together: each eye's model is its own.
  const auto apart = [](double a, double sa, double b, double sb) {
    return std::abs(a - b) > 3 * (sa + sb);
  };
  EXPECT_TRUE(apart(left_->camera.cx, left_->deviation.cx, right_->camera.cx, right_->deviation.cx))
      << left_->camera.cx << " vs " << right_->camera.cx;
  EXPECT_TRUE(apart(left_->camera.cy, left_->deviation.cy, right_->camera.cy, right_->deviation.cy))
      << left_->camera.cy << " vs " << right_->camera.cy;
}

TEST(CalibrationChessboardRefusals, TooFewBoardsSaysHowManyWereFound) {
  std::vector<ChessboardImage> images = eyeImages("left", 3);
  images.push_back({"blank", cv::Mat(480, 640, CV_8UC1, cv::Scalar(128))});
  images.push_back({"noise", cv::Mat(480, 640, CV_8UC1)});
  cv::randu(images.back().grey, 0, 255);
  try {
    calibrateFromChessboards(images, kPattern);
    FAIL() << "three boards were accepted";
  } catch (const ChessboardError& e) {
    EXPECT_STREQ(e.what(), "found 3 9x6 boards in 5 images; need at least 5");
    ASSERT_EQ(e.views().size(), 5u);
    EXPECT_EQ(e.views()[3].reason, "no 9x6 board found");
    EXPECT_EQ(e.views()[4].reason, "no 9x6 board found");
  }
}

TEST(CalibrationChessboardRefusals, UnusableImagesAreReportedAndLeftOut) {
  std::vector<ChessboardImage> images = eyeImages("left", 6);
  cv::Mat half;
  cv::resize(images[0].grey, half, {320, 240});
  images.push_back({"half size", half});
  images.push_back({"empty", cv::Mat()});
  images.push_back({"float", cv::Mat(480, 640, CV_32FC1, cv::Scalar(0.5))});
  images.push_back({"no board", cv::Mat(480, 640, CV_8UC1, cv::Scalar(200))});
  const ChessboardIntrinsics fit = calibrateFromChessboards(images, kPattern);
  EXPECT_EQ(fit.boards_used, 6);
  ASSERT_EQ(fit.views.size(), 10u);
  EXPECT_EQ(fit.views[6].reason, "size 320x240 differs from the first image's 640x480");
  EXPECT_EQ(fit.views[7].reason, "empty image");
  EXPECT_EQ(fit.views[8].reason, "not an 8-bit grey or BGR image");
  EXPECT_EQ(fit.views[9].reason, "no 9x6 board found");
  for (std::size_t i = 6; i < fit.views.size(); ++i) EXPECT_FALSE(fit.views[i].used);
  EXPECT_LT(fit.rms_px, 0.5);
}

TEST(CalibrationChessboardRefusals, ASquarePatternOrNoImagesIsRefused) {
  EXPECT_THROW(calibrateFromChessboards(eyeImages("left", 1), {6, 6, 25.0}), ChessboardError);
  EXPECT_THROW(calibrateFromChessboards(eyeImages("left", 1), {9, 6, 0.0}), ChessboardError);
  EXPECT_THROW(calibrateFromChessboards({}, kPattern), ChessboardError);
}

TEST(CalibrationChessboardRefusals, TheWrongPatternFindsNoBoard) {
  // 7x5 inner corners is not what these boards have: nothing is found, nothing is fitted.
  try {
    calibrateFromChessboards(eyeImages("right", 2), {7, 5, 25.0});
    FAIL() << "a 7x5 pattern was found on 9x6 boards";
  } catch (const ChessboardError& e) {
    EXPECT_STREQ(e.what(), "found 0 7x5 boards in 2 images; need at least 5");
  }
}

}  // namespace
}  // namespace vergence::calibration

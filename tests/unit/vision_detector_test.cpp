// Face detector on a still photo: full frame, tracking window, size range, cascade lookup.
#include "vergence/build_paths.hpp"
#include <gtest/gtest.h>

#include <cstdlib>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "vergence/vision/face_detector.hpp"

namespace vergence::vision {
namespace {

cv::Mat headGray() {
  cv::Mat image = cv::imread(std::string(VERGENCE_TEST_DATA_DIR) + "/astronaut-head.png");
  EXPECT_FALSE(image.empty());
  cv::Mat gray;
  cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  return gray;
}

// The photo placed in a 640x480 frame at an offset, as a camera would see it.
cv::Mat inFrame(const cv::Mat& gray, cv::Point at) {
  cv::Mat frame(480, 640, CV_8UC1, cv::Scalar(90));
  gray.copyTo(frame(cv::Rect(at, gray.size())));
  return frame;
}

TEST(FaceDetector, FindsTheAstronautsFaceWithTheSeedsSettings) {
  FaceDetector detector(DetectorConfig{});
  const auto faces = detector.detectFull(headGray());
  ASSERT_EQ(faces.size(), 1u);
  // The data README: the cascade finds the face at (43,52,100,100).
  EXPECT_NEAR(faces[0].box.x, 43, 3);
  EXPECT_NEAR(faces[0].box.y, 52, 3);
  EXPECT_NEAR(faces[0].box.width, 100, 6);
  EXPECT_GT(faces[0].neighbours, 2);
}

TEST(FaceDetector, WindowSearchReturnsFrameCoordinates) {
  FaceDetector detector(DetectorConfig{});
  const cv::Mat frame = inFrame(headGray(), {300, 150});
  const auto faces = detector.detectInWindow(frame, cv::Rect(300, 160, 200, 200), 70, 140);
  ASSERT_EQ(faces.size(), 1u);
  EXPECT_NEAR(faces[0].box.x, 343, 3);
  EXPECT_NEAR(faces[0].box.y, 202, 3);
}

TEST(FaceDetector, WindowWithoutTheFaceOrWrongSizesFindsNothing) {
  FaceDetector detector(DetectorConfig{});
  const cv::Mat frame = inFrame(headGray(), {300, 150});
  EXPECT_TRUE(detector.detectInWindow(frame, cv::Rect(0, 0, 250, 250), 20, 0).empty());
  // Only faces far smaller than the one there: the size range excludes it.
  EXPECT_TRUE(detector.detectInWindow(frame, cv::Rect(300, 160, 200, 200), 20, 50).empty());
}

TEST(FaceDetector, LbpCascadesWorkToo) {
  DetectorConfig config;
  config.cascade = "/usr/share/opencv4/lbpcascades/lbpcascade_frontalface_improved.xml";
  FaceDetector detector(config);
  const auto faces = detector.detectFull(headGray());
  ASSERT_GE(faces.size(), 1u);
  EXPECT_NEAR(faces[0].box.x + faces[0].box.width / 2.0, 93, 10);
}

TEST(FaceDetector, MissingCascadeIsNamed) {
  DetectorConfig config;
  config.cascade = "no_such_cascade.xml";
  try {
    FaceDetector detector(config);
    FAIL() << "loaded a cascade that does not exist";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_cascade.xml"), std::string::npos);
  }
}

TEST(FaceDetector, CascadeNameResolvedInTheEnvironmentFolderFirst) {
  ::setenv("VERGENCE_CASCADE_DIR", "/usr/share/opencv4/lbpcascades", 1);
  EXPECT_EQ(FaceDetector::resolveCascadePath("lbpcascade_frontalface.xml"),
            "/usr/share/opencv4/lbpcascades/lbpcascade_frontalface.xml");
  // Not there: the compiled-in folder.
  EXPECT_EQ(FaceDetector::resolveCascadePath("haarcascade_frontalface_alt.xml"),
            std::string(VERGENCE_CASCADE_DIR) + "/haarcascade_frontalface_alt.xml");
  ::unsetenv("VERGENCE_CASCADE_DIR");
  EXPECT_EQ(FaceDetector::resolveCascadePath("/a/path.xml"), "/a/path.xml");
}

}  // namespace
}  // namespace vergence::vision

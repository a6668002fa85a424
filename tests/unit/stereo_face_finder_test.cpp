// Both eyes' face search over many frames: the same face found in each, and the heap where it
// was (a thread per frame once left OpenCV's thread-local data behind, 850 bytes a frame).
#include "vergence/vision/stereo_face_finder.hpp"

#include "vergence/build_paths.hpp"
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "vergence/app/process_memory.hpp"

namespace vergence::vision {
namespace {

// A photo placed in a 640x480 colour frame, as a camera would see it.
rig::Frame frameWithFaceAt(cv::Point at, double time_s, const char* photo_file = "astronaut-head.png") {
  const cv::Mat photo = cv::imread(std::string(VERGENCE_TEST_DATA_DIR) + "/" + photo_file);
  EXPECT_FALSE(photo.empty());
  rig::Frame frame;
  frame.image = cv::Mat(480, 640, CV_8UC3, cv::Scalar(90, 90, 90));
  photo.copyTo(frame.image(cv::Rect(at, photo.size())));
  frame.timestamp_s = time_s;
  return frame;
}

rig::StereoFrame stereoFrame(double time_s) {
  // The data README: the cascade finds the face at (43,52,100,100) in the photo.
  return {frameWithFaceAt({300, 150}, time_s), frameWithFaceAt({260, 150}, time_s)};
}

TEST(StereoFaceFinder, FindsTheFaceInBothEyesFrameAfterFrame) {
  StereoFaceFinder finder(DetectorConfig{}, 5);
  for (int i = 0; i < 20; ++i) {
    const StereoFaces faces = finder.find(stereoFrame(i / 30.0));
    ASSERT_TRUE(faces.both()) << "frame " << i;
    EXPECT_NEAR(faces.eyes[0]->box.x, 343, 4);
    EXPECT_NEAR(faces.eyes[1]->box.x, 303, 4);
    // The right centre is the left's face point found in the right image: 40 px to the left.
    EXPECT_NEAR(faces.eyes[0]->centre.x - faces.eyes[1]->centre.x, 40, 0.5);
    EXPECT_FALSE(faces.pair_refused);
  }
  EXPECT_TRUE(finder.tracking(0));
  EXPECT_TRUE(finder.tracking(1));
}

// Two people side by side, each seen by one eye only, at the same height and size: the boxes
// pair, the faces do not. The left eye keeps its face; no depth is read from the two.
TEST(StereoFaceFinder, TwoDifferentFacesAtTheSameHeightAndSizeAreNotAPair) {
  StereoFaceFinder finder(DetectorConfig{}, 5);
  for (int i = 0; i < 10; ++i) {
    const rig::StereoFrame frame{frameWithFaceAt({260, 150}, i / 30.0),
                                 frameWithFaceAt({260, 150}, i / 30.0, "megamind-head.png")};
    const StereoFaces faces = finder.find(frame);
    ASSERT_EQ(faces.candidates[0], 1u) << "frame " << i;
    ASSERT_EQ(faces.candidates[1], 1u) << "frame " << i;  // the other face is found...
    ASSERT_TRUE(faces.eyes[0]);
    EXPECT_NEAR(faces.eyes[0]->box.x, 303, 4);
    EXPECT_FALSE(faces.eyes[1]) << "frame " << i;          // ...and not taken for this one
    EXPECT_TRUE(faces.pair_refused);
    ASSERT_TRUE(faces.pair_likeness);
    EXPECT_LT(*faces.pair_likeness, 0.6);
    EXPECT_FALSE(faces.match_score);
  }
  // The same face in the right eye then pairs at once.
  const StereoFaces faces = finder.find(stereoFrame(1.0));
  EXPECT_TRUE(faces.both());
  EXPECT_FALSE(faces.pair_refused);
  ASSERT_TRUE(faces.pair_likeness);
  EXPECT_GT(*faces.pair_likeness, 0.9);
}

TEST(StereoFaceFinder, ManyFramesLeaveTheHeapWhereItWas) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer replaces malloc: glibc's arenas, which this reads, are unused";
#endif
  StereoFaceFinder finder(DetectorConfig{}, 5);
  const rig::StereoFrame frame = stereoFrame(0);
  // Warm: the cascades' buffers, the trackers' windows and the anchor are allocated once.
  for (int i = 0; i < 30; ++i) finder.find(frame);
  const std::size_t before = app::readProcessMemory().heap_in_use_bytes;
  constexpr int kFrames = 600;
  for (int i = 0; i < kFrames; ++i) ASSERT_TRUE(finder.find(frame).both());
  const std::size_t after = app::readProcessMemory().heap_in_use_bytes;
  const double per_frame = (double(after) - double(before)) / kFrames;
  // A thread per frame held 30 bytes a frame here on a quiet machine (850 for each frame whose
  // grey conversion found OpenCV's pool idle; 44 % of them in the busy server), the helper
  // thread 0.4: what is allocated once a frame and freed comes to nothing.
  EXPECT_LT(per_frame, 10.0) << "heap in use grew " << (after - before) << " bytes over "
                              << kFrames << " frames";
}

}  // namespace
}  // namespace vergence::vision

// False faces in the background of one or both eyes (faint, small faces pasted into the
// frames, as the detector's false positives in a room are): the loop locks onto the real face
// and never onto a false one.
#include "vergence/build_paths.hpp"
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "loop_test_support.hpp"
#include "vergence/experiment/fixation.hpp"
#include "vergence/vision/face_detector.hpp"

namespace vergence::loop {
namespace {

using experiment::FixationResult;
using experiment::fixateOn;

struct FalseFace {
  int eye;          // 0 left, 1 right
  cv::Rect where;   // in that eye's image
};

class FalseFaceCameras final : public rig::StereoCamera {
 public:
  FalseFaceCameras(rig::StereoCamera& inner, std::vector<FalseFace> faces)
      : inner_(inner), faces_(std::move(faces)) {
    face_ = cv::imread(std::string(VERGENCE_TEST_DATA_DIR) + "/astronaut-head.png");
  }
  std::optional<rig::StereoFrame> next(double timeout_s) override {
    auto frame = inner_.next(timeout_s);
    if (!frame) return frame;
    frame->left.image = frame->left.image.clone();
    frame->right.image = frame->right.image.clone();
    for (const FalseFace& f : faces_) {
      cv::Mat& image = f.eye == 0 ? frame->left.image : frame->right.image;
      cv::Mat small;
      cv::resize(face_, small, f.where.size(), 0, 0, cv::INTER_AREA);
      // Faint, like a face-like pattern in a poster, not a second person.
      cv::addWeighted(small, 0.55, image(f.where), 0.45, 0, image(f.where));
    }
    return frame;
  }
  rig::StereoCameraStatus status() const override { return inner_.status(); }
  int width() const override { return inner_.width(); }
  int height() const override { return inner_.height(); }
  void setLatencyS(int eye, std::optional<double> latency_s) override { inner_.setLatencyS(eye, latency_s); }
  const std::vector<FalseFace>& falseFaces() const { return faces_; }

 private:
  rig::StereoCamera& inner_;
  std::vector<FalseFace> faces_;
  cv::Mat face_;
};

class FalseFaceRig final : public rig::Rig {
 public:
  FalseFaceRig(sim::SimulatedRig& inner, std::vector<FalseFace> faces)
      : inner_(inner), cameras_(inner.cameras(), std::move(faces)) {}
  rig::Clock& clock() override { return inner_.clock(); }
  rig::StereoCamera& cameras() override { return cameras_; }
  rig::ServoController& servos() override { return inner_.servos(); }
  rig::SimulationControl* simulation() override { return &inner_; }
  const FalseFaceCameras& falseCameras() const { return cameras_; }

 private:
  sim::SimulatedRig& inner_;
  FalseFaceCameras cameras_;
};

bool onAFalseFace(const LoopStatus& s, const std::vector<FalseFace>& faces) {
  for (const FalseFace& f : faces) {
    const auto& box = s.faces[f.eye];
    if (box && (cv::Rect2d(f.where) & box->box).area() > 0.3 * box->box.area()) return true;
  }
  return false;
}

void locksOntoTheRealFace(const std::vector<FalseFace>& false_faces) {
  const Config config = testing::steppedConfig(100, "geometric");
  auto sim = sim::makeSimulatedRig(config);
  FalseFaceRig rig(*sim, false_faces);
  ControlLoop loop(config, rig, nullptr);
  // The pasted faces must be what the detector would take: check it finds them alone.
  for (const cv::Vec3d& target : {cv::Vec3d(0, 0, 600), cv::Vec3d(80, 40, 400), cv::Vec3d(-60, 0, 1000)}) {
    const FixationResult r = fixateOn(loop, *sim, target, 300, 10);
    ASSERT_TRUE(r.converged);
    ASSERT_TRUE(r.depth_mm);
    const double true_depth = sim->simulationState().true_depth_mm;
    EXPECT_NEAR(*r.depth_mm, true_depth, 0.02 * true_depth);
    EXPECT_FALSE(onAFalseFace(loop.status(), false_faces));
  }
  for (int i = 0; i < 60; ++i) {
    loop.step(1.0);
    EXPECT_FALSE(onAFalseFace(loop.status(), false_faces)) << "frame " << i;
  }
}

TEST(LoopFalseFaces, TheDetectorDoesFindThePastedFaces) {
  const Config config = testing::steppedConfig(100, "geometric");
  auto sim = sim::makeSimulatedRig(config);
  FalseFaceCameras cameras(sim->cameras(), {{0, {40, 40, 64, 78}}, {0, {520, 330, 56, 68}}});
  auto frame = cameras.next(1.0);
  ASSERT_TRUE(frame);
  cv::Mat gray;
  cv::cvtColor(frame->left.image, gray, cv::COLOR_BGR2GRAY);
  vision::FaceDetector detector(config.detector);
  int found = 0;
  for (const auto& d : detector.detectFull(gray)) {
    for (const auto& f : cameras.falseFaces()) found += (cv::Rect(f.where) & d.box).area() > 0;
  }
  EXPECT_GE(found, 1);
}

TEST(LoopFalseFaces, InOneEye) {
  locksOntoTheRealFace({{0, {40, 40, 64, 78}}, {0, {520, 330, 56, 68}}});
}

TEST(LoopFalseFaces, InBothEyesEvenAtTheSameHeightAndSize) {
  locksOntoTheRealFace({{0, {40, 40, 64, 78}}, {1, {500, 40, 64, 78}}, {1, {30, 360, 50, 60}}});
}

}  // namespace
}  // namespace vergence::loop

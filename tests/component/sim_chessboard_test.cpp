// The simulated rig's chessboard (procedure 2 on the simulator): the target shows a 9x6 board,
// its corners land in each eye's frames where the eye's true lens puts them, and calibrating
// each eye from frames grabbed at several board poses recovers that lens (the truth is read
// from the renderer here, in the test; the server never reads it).
#include <gtest/gtest.h>

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "vergence/build_paths.hpp"
#include "vergence/calibration/chessboard_intrinsics.hpp"
#include "vergence/sim/simulated_rig.hpp"

namespace vergence::sim {
namespace {

Config chessboardRig(const std::string& profile) {
  Config config;
  config.servos = defaultServos();
  config.sim.realtime = false;
  config.sim.profile = profile;
  // Seed 12's lenses bend opposite ways (left barrel, k1 -0.056; right pincushion, k1 +0.055)
  // and their principal points sit 7 px off the centre: each eye must find its own.
  config.sim.seed = 12;
  config.sim.face_image = std::string(VERGENCE_TEST_DATA_DIR) + "/astronaut-head.png";
  config.sim.target.motion = SimMotion::Fixed;
  config.sim.target.show = SimTargetShow::Chessboard;
  return config;
}

struct BoardPose {
  cv::Vec3d centre_mm;
  std::array<double, 3> orientation_deg;
};

// Relative to the eye that calibrates (its optical centre, looking ahead): near enough that the
// board spans a good part of the frame, spread over the field out to its corners (where the
// lens's distortion shows, and without which k1 trades against fx) and turned both ways by up
// to 40 degrees (fronto-parallel boards alone cannot tell the focal length from the distance).
const std::vector<BoardPose> kPoses = {
    {{0, 0, 380}, {0, 0, 0}},         {{0, 0, 420}, {30, 0, 0}},
    {{0, 0, 420}, {-30, 0, 0}},       {{0, 0, 420}, {0, 30, 0}},
    {{0, 0, 420}, {0, -30, 0}},       {{-90, -60, 450}, {20, 20, 10}},
    {{90, -60, 450}, {-20, 20, -10}}, {{-90, 60, 450}, {25, -20, 5}},
    {{90, 60, 450}, {-25, -20, -5}},  {{0, 0, 500}, {35, 15, 20}},
    {{0, 0, 500}, {-15, -35, -20}},   {{-40, 30, 360}, {10, 25, 0}},
    {{0, 0, 450}, {40, 0, 0}},        {{0, 0, 450}, {-40, 0, 0}},
    {{0, 0, 450}, {0, 40, 0}},        {{0, 0, 450}, {0, -40, 0}},
    {{-100, -70, 400}, {10, 10, 0}},  {{100, -70, 400}, {-10, 10, 0}},
    {{-100, 70, 400}, {10, -10, 0}},  {{100, 70, 400}, {-10, -10, 0}},
};

// Both eyes' grey frames with the target held at `pose`: the second frame after placing it,
// so a camera latency of a frame cannot deliver the board's previous pose.
std::array<cv::Mat, 2> grab(SimulatedRig& rig, const BoardPose& pose) {
  SimTargetConfig target;
  target.motion = SimMotion::Fixed;
  target.show = SimTargetShow::Chessboard;
  target.position_mm = {pose.centre_mm[0], pose.centre_mm[1], pose.centre_mm[2]};
  target.orientation_deg = pose.orientation_deg;
  rig.setTargetMotion(target);
  std::optional<rig::StereoFrame> frame;
  for (int i = 0; i < 2; ++i) frame = rig.cameras().next(1.0);
  std::array<cv::Mat, 2> grey;
  cv::cvtColor(frame->left.image, grey[0], cv::COLOR_BGR2GRAY);
  cv::cvtColor(frame->right.image, grey[1], cv::COLOR_BGR2GRAY);
  return grey;
}

const calibration::ChessboardPattern kPattern{9, 6, 25.0};

TEST(SimChessboard, CornersLandWhereTheTrueLensPutsThem) {
  const Config config = chessboardRig("seed-like");
  auto rig = makeSimulatedRig(config);
  const BoardPose pose{{40, -30, 420}, {20, -15, 10}};
  const std::array<cv::Mat, 2> grey = grab(*rig, pose);
  const std::vector<cv::Vec3d> corners =
      rig->renderer().chessboard().innerCorners(pose.centre_mm, pose.orientation_deg);
  for (int e = 0; e < 2; ++e) {
    const auto eye = static_cast<geometry::Eye>(e);
    const std::vector<cv::Point2f> found = calibration::findChessboard(grey[e], kPattern);
    ASSERT_EQ(found.size(), corners.size()) << "eye " << e;
    const rig::SimulationState state = rig->simulationState();
    // The detector may number the board from either end; compare both ways, keep the better.
    double forward = 0, backward = 0;
    for (std::size_t i = 0; i < corners.size(); ++i) {
      const std::optional<cv::Point2d> truth =
          rig->renderer().project(state.physical, eye, corners[i]);
      ASSERT_TRUE(truth);
      // OpenCV's corners are at pixel centres = integers; the models' at pixel edges.
      const cv::Point2d f(found[i].x + 0.5, found[i].y + 0.5);
      const cv::Point2d b(found[corners.size() - 1 - i].x + 0.5,
                          found[corners.size() - 1 - i].y + 0.5);
      forward = std::max(forward, cv::norm(f - *truth));
      backward = std::max(backward, cv::norm(b - *truth));
    }
    // Sensor noise (2 grey levels) and blur (0.7 px) in seed-like: a tenth of a pixel or two.
    EXPECT_LT(std::min(forward, backward), 0.25) << "eye " << e;
  }
}

TEST(SimChessboard, EachEyeCalibratesToItsTrueLens) {
  const Config config = chessboardRig("seed-like");
  auto rig = makeSimulatedRig(config);
  std::array<std::vector<calibration::ChessboardImage>, 2> images;
  for (int e = 0; e < 2; ++e) {
    const cv::Vec3d eye_at =
        rig->renderer()
            .head()
            .eyePose(rig->simulationState().physical, static_cast<geometry::Eye>(e))
            .position;
    for (std::size_t p = 0; p < kPoses.size(); ++p) {
      const BoardPose pose{kPoses[p].centre_mm + cv::Vec3d(eye_at[0], eye_at[1], 0),
                           kPoses[p].orientation_deg};
      images[e].push_back({"pose " + std::to_string(p + 1), grab(*rig, pose)[e]});
    }
  }
  for (int e = 0; e < 2; ++e) {
    const calibration::ChessboardIntrinsics fit = calibrateFromChessboards(images[e], kPattern);
    const geometry::CameraModel& truth = rig->renderer().camera(static_cast<geometry::Eye>(e));
    std::printf(
        "eye %d: %d boards, rms %.3f px; fx %.2f +- %.2f (true %.2f, %+.3f %%) fy %.2f (%.2f) "
        "cx %.2f (%.2f) cy %.2f (%.2f) k1 %.4f k2 %.4f\n",
        e, fit.boards_used, fit.rms_px, fit.camera.fx, fit.deviation.fx, truth.fx(),
        100 * (fit.camera.fx / truth.fx() - 1), fit.camera.fy, truth.fy(), fit.camera.cx,
        truth.cx(), fit.camera.cy, truth.cy(), fit.camera.distortion[0], fit.camera.distortion[1]);
    EXPECT_EQ(fit.boards_used, static_cast<int>(kPoses.size())) << "eye " << e;
    EXPECT_LT(fit.rms_px, 0.3) << "eye " << e;
    // The bound for fx; fy and the principal point as well as the fit's own spread.
    EXPECT_NEAR(fit.camera.fx, truth.fx(), 0.005 * truth.fx()) << "eye " << e;
    EXPECT_NEAR(fit.camera.fy, truth.fy(), 0.005 * truth.fy()) << "eye " << e;
    EXPECT_NEAR(fit.camera.cx, truth.cx(), std::max(1.0, 4 * fit.deviation.cx)) << "eye " << e;
    EXPECT_NEAR(fit.camera.cy, truth.cy(), std::max(1.0, 4 * fit.deviation.cy)) << "eye " << e;
    // The whole lens, its distortion with it: where the fitted model puts the true rays through
    // the middle 80 % of the frame. A model that missed seed-like's k1 (up to 0.06) would be
    // several pixels off toward the edges.
    const geometry::CameraModel fitted =
        geometry::CameraModel::fromCalibration(truth.width(), truth.height(), fit.camera);
    // The same for the true pinhole without its distortion, for scale.
    const geometry::CameraModel pinhole = geometry::CameraModel::fromCalibration(
        truth.width(), truth.height(), {truth.fx(), truth.fy(), truth.cx(), truth.cy(), {}});
    double worst = 0, undistorted = 0;
    for (double u = 0.1; u <= 0.9 + 1e-9; u += 0.1) {
      for (double v = 0.1; v <= 0.9 + 1e-9; v += 0.1) {
        const cv::Point2d pixel(u * truth.width(), v * truth.height());
        const cv::Vec3d ray = truth.pixelToRay(pixel);
        const std::optional<cv::Point2d> there = fitted.project(ray), flat = pinhole.project(ray);
        ASSERT_TRUE(there && flat);
        worst = std::max(worst, cv::norm(*there - pixel));
        undistorted = std::max(undistorted, cv::norm(*flat - pixel));
      }
    }
    std::printf(
        "eye %d: true k1 %.4f k2 %.4f; the fitted model is off the true lens by %.2f px "
        "at most (without its distortion: %.2f px)\n",
        e, truth.distortion().at(0), truth.distortion().at(1), worst, undistorted);
    EXPECT_LT(worst, 1.2) << "eye " << e;  // measured 0.74 and 0.89 px
    EXPECT_LT(worst, 0.25 * undistorted) << "eye " << e;
  }
}

}  // namespace
}  // namespace vergence::sim

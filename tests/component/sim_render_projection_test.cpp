// The rendered target lands on the pixel the contract's geometry predicts (within 1 px), for
// random head poses, FoVs and target points: a bright marker at the billboard's anchor is
// rendered alone and found by its centroid.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <random>

#include "vergence/sim/scene_renderer.hpp"

namespace vergence::sim {
namespace {

// Black board, a white disc of radius 4 texels on the anchor.
FaceBillboard markerBoard() {
  cv::Mat texture(101, 101, CV_8UC3, cv::Scalar::all(0));
  cv::circle(texture, {50, 50}, 4, cv::Scalar::all(255), cv::FILLED, cv::LINE_AA);
  return FaceBillboard(texture, {{50.5, 50.5}, 101}, 150);  // pixel 50's centre is edge 50.5
}

// Intensity centroid, in pixel edges as CameraModel::project answers.
std::optional<cv::Point2d> markerAt(const cv::Mat& image) {
  cv::Mat grey;
  cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  const cv::Moments m = cv::moments(grey);
  if (m.m00 <= 0) return std::nullopt;
  return cv::Point2d(m.m10 / m.m00 + 0.5, m.m01 / m.m00 + 0.5);
}

double uniform(std::mt19937& rng, double low, double high) {
  return low + (high - low) * (static_cast<double>(rng()) / 4294967296.0);
}

TEST(SimRenderProjection, MarkerLandsOnThePredictedPixelWithinOnePixel) {
  std::mt19937 rng(2012);
  const geometry::HeadKinematics head(100);
  int checked = 0;
  double worst = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const double hfov = uniform(rng, 55, 85);
    const geometry::CameraModel camera = geometry::CameraModel::fromFov(640, 480, hfov);
    const SceneRenderer renderer(Scene::empty(), markerBoard(), 100, {camera, camera});
    const geometry::HeadAngles angles{uniform(rng, -30, 30), uniform(rng, -20, 20),
                                      uniform(rng, -5, 12), uniform(rng, -5, 12)};
    // A point on a random pixel's ray of the left eye, 200 to 1500 mm along the axis.
    const cv::Point2d aim(uniform(rng, 40, 600), uniform(rng, 40, 440));
    const double along = uniform(rng, 200, 1500);
    const cv::Vec3d target =
        head.eyePose(angles, geometry::Eye::Left).toWorld(camera.pixelToRay(aim) * along);
    for (geometry::Eye eye : {geometry::Eye::Left, geometry::Eye::Right}) {
      const std::optional<cv::Point2d> expected =
          camera.project(head.eyePose(angles, eye).toLocal(target));
      if (!expected || !cv::Rect2d(30, 30, 580, 420).contains(*expected)) continue;
      const std::optional<cv::Point2d> found = markerAt(renderer.render(angles, eye, target));
      ASSERT_TRUE(found.has_value());
      const double error = cv::norm(*found - *expected);
      EXPECT_LT(error, 1.0) << "trial " << trial << " eye " << static_cast<int>(eye) << " at "
                            << *expected;
      worst = std::max(worst, error);
      ++checked;
    }
  }
  EXPECT_GE(checked, 60);
  std::printf("marker vs prediction: %d views, worst error %.3f px\n", checked, worst);
}

TEST(SimRenderProjection, EachEyeUsesItsOwnIntrinsics) {
  // The error profile gives the eyes different FoVs: the same point must land where each
  // eye's own model says, so a wrong (shared) model would show.
  const geometry::CameraModel left = geometry::CameraModel::fromFov(640, 480, 73);
  const geometry::CameraModel right = geometry::CameraModel::fromFov(640, 480, 77);
  const SceneRenderer renderer(Scene::empty(), markerBoard(), 100, {left, right});
  const geometry::HeadAngles angles{0, 0, 0, 0};
  const cv::Vec3d target(150, 90, 600);
  const geometry::HeadKinematics head(100);
  for (auto [eye, camera] :
       {std::pair{geometry::Eye::Left, left}, std::pair{geometry::Eye::Right, right}}) {
    const cv::Point2d expected = *camera.project(head.eyePose(angles, eye).toLocal(target));
    const cv::Point2d found = *markerAt(renderer.render(angles, eye, target));
    EXPECT_LT(cv::norm(found - expected), 0.5);
  }
}

}  // namespace
}  // namespace vergence::sim

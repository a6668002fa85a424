// The renderer's primitive on tiny images: a plane lands where the pinhole model says, planes
// behind the eye draw nothing, planes through the eye's near plane draw only their front part,
// and sensor effects are exact no-ops when off and repeatable when on.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "vergence/sim/scene_renderer.hpp"
#include "vergence/sim/sensor_effects.hpp"

namespace vergence::sim {
namespace {

const geometry::CameraModel kCamera = geometry::CameraModel::fromFov(80, 60, 90);
const geometry::Pose kAtOrigin{};

TexturedPlane whiteSquare(double z, double half_mm) {
  const cv::Mat texture(10, 10, CV_8UC3, cv::Scalar::all(255));
  const double step = 2 * half_mm / 10;
  return TexturedPlane::make(texture, {-half_mm, -half_mm, z}, {step, 0, 0}, {0, step, 0});
}

int litPixels(const cv::Mat& image) {
  cv::Mat grey;
  cv::extractChannel(image, grey, 0);
  return cv::countNonZero(grey);
}

TEST(SimSceneRenderer, PlaneInFrontCoversItsProjection) {
  cv::Mat image(60, 80, CV_8UC3, cv::Scalar::all(0));
  // 90 deg FoV: fx = 40. A 500 mm half-width square at 1000 mm spans 20 px either side.
  SceneRenderer::drawPlane(image, whiteSquare(1000, 500), kAtOrigin, kCamera);
  EXPECT_EQ(image.at<cv::Vec3b>(30, 40)[0], 255);
  EXPECT_EQ(image.at<cv::Vec3b>(11, 21)[0], 255);
  EXPECT_EQ(image.at<cv::Vec3b>(8, 17)[0], 0);
  EXPECT_NEAR(litPixels(image), 40 * 40, 2 * 40 * 2);
}

TEST(SimSceneRenderer, PlaneBehindDrawsNothing) {
  cv::Mat image(60, 80, CV_8UC3, cv::Scalar::all(0));
  SceneRenderer::drawPlane(image, whiteSquare(-1000, 500), kAtOrigin, kCamera);
  EXPECT_EQ(litPixels(image), 0);
}

TEST(SimSceneRenderer, PlaneThroughTheEyeDrawsOnlyItsFront) {
  // A floor 100 mm below the eye, from 1 m behind to 1 m ahead: only the lower half of the
  // frame may see it. Unclipped, the warp would paint the upper half with the part behind.
  const cv::Mat texture(20, 20, CV_8UC3, cv::Scalar::all(200));
  const TexturedPlane floor =
      TexturedPlane::make(texture, {-1000, 100, -1000}, {100, 0, 0}, {0, 0, 100});
  cv::Mat image(60, 80, CV_8UC3, cv::Scalar::all(0));
  SceneRenderer::drawPlane(image, floor, kAtOrigin, kCamera);
  EXPECT_EQ(litPixels(image.rowRange(0, 30)), 0);
  EXPECT_GT(litPixels(image.rowRange(33, 60)), 27 * 80 * 9 / 10);
}

TEST(SimSceneRenderer, RendersTheFaceAtTheTargetFromTheEyesPose) {
  cv::Mat texture(40, 40, CV_8UC3, cv::Scalar::all(0));
  texture(cv::Rect(18, 18, 4, 4)).setTo(cv::Scalar::all(255));
  const FaceBillboard face(texture, {{20, 20}, 20}, 100);  // 5 mm per texel
  const SceneRenderer renderer(Scene::empty(), face, 100, {kCamera, kCamera});
  const geometry::HeadAngles angles{5, -3, 2, 4};
  const cv::Vec3d target(30, 20, 800);
  for (geometry::Eye eye : {geometry::Eye::Left, geometry::Eye::Right}) {
    const cv::Mat image = renderer.render(angles, eye, target);
    cv::Mat grey;
    cv::extractChannel(image, grey, 0);
    const cv::Moments m = cv::moments(grey);
    ASSERT_GT(m.m00, 0);
    const cv::Point2d found(m.m10 / m.m00 + 0.5, m.m01 / m.m00 + 0.5);  // pixel centres -> edges
    const geometry::HeadKinematics head(100);
    const cv::Point2d expected = *kCamera.project(head.eyePose(angles, eye).toLocal(target));
    EXPECT_NEAR(found.x, expected.x, 0.3);
    EXPECT_NEAR(found.y, expected.y, 0.3);
  }
}

TEST(SimSensorEffects, OffIsExactAndOnIsRepeatable) {
  cv::Mat image(30, 40, CV_8UC3);
  cv::randu(image, 0, 255);
  cv::Mat same = image.clone();
  const SensorEffects off(image.size(), 0, 0, 1);
  EXPECT_FALSE(off.active());
  off.apply(same, 1, 0);
  EXPECT_EQ(cv::norm(same, image, cv::NORM_INF), 0);
  const SensorEffects on(image.size(), 0.8, 2.0, 42), twin(image.size(), 0.8, 2.0, 42);
  cv::Mat a = image.clone(), b = image.clone(), c = image.clone(), d = image.clone();
  on.apply(a, 7, 0);
  twin.apply(b, 7, 0);
  on.apply(c, 8, 0);
  on.apply(d, 7, 1);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0);  // same seed, frame and eye: same noise
  EXPECT_GT(cv::norm(a, c, cv::NORM_INF), 0);  // next frame: other noise
  EXPECT_GT(cv::norm(a, d, cv::NORM_INF), 0);  // other eye: other noise
  EXPECT_GT(cv::norm(a, image, cv::NORM_L1) / image.total(), 1.0);
}

TEST(SimSensorEffects, NoiseHasTheConfiguredSigma) {
  const cv::Mat grey(120, 160, CV_8UC3, cv::Scalar::all(128));
  cv::Mat noisy = grey.clone();
  SensorEffects(grey.size(), 0, 3.0, 9).apply(noisy, 3, 0);
  cv::Mat difference;
  cv::subtract(noisy, grey, difference, cv::noArray(), CV_32F);
  cv::Scalar mean, sigma;
  cv::meanStdDev(difference.reshape(1), mean, sigma);
  EXPECT_NEAR(mean[0], 0, 0.1);
  EXPECT_NEAR(sigma[0], 3.0, 0.15);
}

}  // namespace
}  // namespace vergence::sim

// Forward/inverse kinematics, camera model and both triangulations, number for number.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "vergence/geometry/camera_model.hpp"
#include "vergence/geometry/head_kinematics.hpp"
#include "vergence/geometry/triangulation.hpp"
#include "vergence/geometry/uncertainty.hpp"
#include "vergence/geometry/vergence_step.hpp"

using namespace vergence::geometry;

namespace {
constexpr double kDeg = M_PI / 180.0;

// Projects a base-frame point into one eye: the pixel, or nullopt when behind it.
std::optional<cv::Point2d> projectInto(const HeadKinematics& head, const CameraModel& cam,
                                       const HeadAngles& a, Eye eye, const cv::Vec3d& p) {
  return cam.project(head.eyePose(a, eye).toLocal(p));
}
}  // namespace

TEST(CameraModel, FovIntrinsicsFollowTheContract) {
  const CameraModel cam = CameraModel::fromFov(640, 480, 75.0);
  EXPECT_NEAR(cam.fx(), 320.0 / std::tan(37.5 * kDeg), 1e-9);
  EXPECT_EQ(cam.fx(), cam.fy());
  EXPECT_EQ(cam.centre(), cv::Point2d(320, 240));
  EXPECT_NEAR(cam.hfovDeg(), 75.0, 1e-9);
  // The image edge is half the FoV off axis.
  EXPECT_NEAR(cam.horizontalAngle({640, 240}) / kDeg, 37.5, 1e-9);
  EXPECT_NEAR(cam.horizontalAngle({0, 240}) / kDeg, -37.5, 1e-9);
}

TEST(CameraModel, CalibratedDistortionRoundTrips) {
  vergence::CameraCalibration c{500, 505, 322, 236, {-0.2, 0.05, 0.001, -0.002, 0.0}};
  const CameraModel cam = CameraModel::fromCalibration(640, 480, c);
  for (cv::Point2d px : {cv::Point2d{100, 80}, {600, 400}, {322, 236}, {10, 470}}) {
    const auto back = cam.project(cam.pixelToRay(px));
    ASSERT_TRUE(back);
    EXPECT_NEAR(back->x, px.x, 1e-3);
    EXPECT_NEAR(back->y, px.y, 1e-3);
  }
}

TEST(HeadKinematics, StraightAheadFixationIsAtanHalfBaselineOverDepth) {
  const HeadKinematics head(100);
  const auto a = head.lookAt({0, 0, 600});
  ASSERT_TRUE(a);
  EXPECT_NEAR(a->pan_deg, 0, 1e-12);
  EXPECT_NEAR(a->tilt_deg, 0, 1e-12);
  EXPECT_NEAR(a->left_deg, std::atan(50.0 / 600.0) / kDeg, 1e-12);
  EXPECT_NEAR(a->right_deg, a->left_deg, 1e-12);
}

TEST(HeadKinematics, SignsMatchTheContract) {
  const HeadKinematics head(100);
  // Positive pan looks right (+x), positive tilt looks up (-y).
  const Pose panned = head.headPose({10, 0, 0, 0});
  EXPECT_GT((panned.rotation * cv::Vec3d(0, 0, 1))[0], 0);
  const Pose tilted = head.headPose({0, 10, 0, 0});
  EXPECT_LT((tilted.rotation * cv::Vec3d(0, 0, 1))[1], 0);
  // Positive left turns the left eye toward the right eye; positive right, the other way.
  EXPECT_GT((head.eyePose({0, 0, 10, 0}, Eye::Left).rotation * cv::Vec3d(0, 0, 1))[0], 0);
  EXPECT_LT((head.eyePose({0, 0, 0, 10}, Eye::Right).rotation * cv::Vec3d(0, 0, 1))[0], 0);
  EXPECT_NEAR(head.eyePose({}, Eye::Left).position[0], -50, 1e-12);
  EXPECT_NEAR(head.eyePose({}, Eye::Right).position[0], 50, 1e-12);
}

TEST(HeadKinematics, LookAtCentresThePointInBothEyes) {
  const HeadKinematics head(100);
  const CameraModel cam = CameraModel::fromFov(640, 480, 75);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> x(-400, 400), y(-300, 300), z(150, 1500);
  for (int i = 0; i < 200; ++i) {
    const cv::Vec3d p{x(rng), y(rng), z(rng)};
    const auto a = head.lookAt(p);
    ASSERT_TRUE(a);
    for (Eye eye : {Eye::Left, Eye::Right}) {
      const auto px = projectInto(head, cam, *a, eye, p);
      ASSERT_TRUE(px);
      EXPECT_NEAR(px->x, 320, 1e-6);
      EXPECT_NEAR(px->y, 240, 1e-6);
    }
    EXPECT_NEAR(head.depthOf(*a, p), cv::norm(p), 1e-6);
  }
}

TEST(HeadKinematics, VergeOnKeepsPanAndTiltAndCentresHorizontally) {
  const HeadKinematics head(250);
  const CameraModel cam = CameraModel::fromFov(640, 480, 75);
  const cv::Vec3d p{120, 0, 500};
  const auto a = head.vergeOn(p, 5, 0);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->pan_deg, 5);
  EXPECT_NE(a->left_deg, a->right_deg);
  for (Eye eye : {Eye::Left, Eye::Right}) {
    const auto px = projectInto(head, cam, *a, eye, p);
    ASSERT_TRUE(px);
    EXPECT_NEAR(px->x, 320, 1e-6);
  }
}

TEST(HeadKinematics, PointOnRayAtDepthLiesOnTheRay) {
  const HeadKinematics head(100);
  const CameraModel cam = CameraModel::fromFov(640, 480, 75);
  const HeadAngles a{4, -3, 2, 6};
  const cv::Vec3d ray = cam.pixelToRay({500, 100});
  const auto p = head.pointOnRayAtDepth(a, Eye::Right, ray, 800);
  ASSERT_TRUE(p);
  EXPECT_NEAR(head.depthOf(a, *p), 800, 1e-9);
  const auto px = projectInto(head, cam, a, Eye::Right, *p);
  ASSERT_TRUE(px);
  EXPECT_NEAR(px->x, 500, 1e-6);
  EXPECT_NEAR(px->y, 100, 1e-6);
}

TEST(Triangulation, Algorithm4ReproducesHandComputedValues) {
  // b = 100, both eyes 4.7636 deg inward: tan = 0.08333, Z = 100 / 0.16667 = 600.
  const double a = std::atan(50.0 / 600.0) / kDeg;
  EXPECT_NEAR(*seedDepthFromVergence(100, a, a), 600.0, 1e-9);
  // The seed's form with 90 - angle, computed by hand for left 10, right 5 degrees:
  // tan(80) = 5.67128, tan(85) = 11.43005; 100 * 64.8230 / 17.1013 = 379.0517 mm.
  EXPECT_NEAR(*seedDepthFromVergence(100, 10, 5), 379.0517, 1e-3);
  // An asymmetric target off to the side: signed angles, one eye turned outward.
  // Point (200, 0, 500), b = 100: left = atan(250/500), right = atan(-150/500).
  EXPECT_NEAR(*seedDepthFromVergence(100, std::atan(0.5) / kDeg, std::atan(-0.3) / kDeg), 500, 1e-9);
  EXPECT_FALSE(seedDepthFromVergence(100, 0, 0));
  EXPECT_FALSE(seedDepthFromVergence(100, -3, 1));
}

TEST(Triangulation, ProjectThenTriangulateRoundTrips) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> x(-500, 500), y(-300, 300), z(150, 2000);
  std::uniform_real_distribution<double> pan(-20, 20), tilt(-15, 15), verg(-5, 15);
  const CameraModel cam = CameraModel::fromFov(640, 480, 75);
  int tested = 0;
  for (int i = 0; i < 2000 && tested < 500; ++i) {
    const HeadKinematics head(i % 2 ? 100.0 : 250.0);
    const HeadAngles a{pan(rng), tilt(rng), verg(rng), verg(rng)};
    const cv::Vec3d p{x(rng), y(rng), z(rng)};
    const auto pl = projectInto(head, cam, a, Eye::Left, p);
    const auto pr = projectInto(head, cam, a, Eye::Right, p);
    if (!pl || !pr) continue;
    const auto t = triangulateRays(head, a, cam.pixelToRay(*pl), cam.pixelToRay(*pr));
    ASSERT_TRUE(t) << "point " << p;
    EXPECT_NEAR(cv::norm(t->point_mm - p), 0, 1e-6);
    EXPECT_NEAR(t->ray_gap_mm, 0, 1e-6);
    EXPECT_NEAR(t->depth_mm, head.depthOf(a, p), 1e-6);
    ++tested;
  }
  EXPECT_EQ(tested, 500);
}

// An eye pitched against the other (no joint can take that out; uncalibrated, a foreign head
// had 11 px of it) skews the rays apart vertically. The depth is the horizontal disparity's:
// the closest approach in space came out short (9 % at 140 cm for 1.5 degrees).
TEST(Triangulation, AVerticalDisparityDoesNotShortenTheDepth) {
  const CameraModel cam = CameraModel::fromFov(640, 480, 75);
  const cv::Matx33d pitch = rotationAboutX(1.5 * kDeg);
  for (const double z : {300.0, 800.0, 1400.0}) {
    for (const double x : {-200.0, 0.0, 150.0}) {
      const HeadKinematics head(100);
      const cv::Vec3d p{x, 40, z};
      const auto aim = head.lookAt({0, 0, z});
      ASSERT_TRUE(aim);
      const auto pl = projectInto(head, cam, *aim, Eye::Left, p);
      const auto pr = projectInto(head, cam, *aim, Eye::Right, p);
      ASSERT_TRUE(pl && pr);
      const cv::Vec3d skewed = pitch * cam.pixelToRay(*pr);  // the right eye pitched 1.5 deg
      const auto t = triangulateRays(head, *aim, cam.pixelToRay(*pl), skewed);
      ASSERT_TRUE(t) << p;
      // Within 1 %: a pitched eye's rays far off its axis do lean sideways a little (0.6 % at
      // 34 degrees off), where the closest approach was 9 % short straight ahead at 140 cm.
      EXPECT_NEAR(t->depth_mm, head.depthOf(*aim, p), 1e-2 * z) << p;
      EXPECT_NEAR(t->point_mm[0], p[0], 1e-2 * z) << p;
      // The gap says how far apart the rays pass: about the pitch times the distance.
      EXPECT_NEAR(t->ray_gap_mm, z * std::tan(1.5 * kDeg), 0.2 * z * std::tan(1.5 * kDeg)) << p;
    }
  }
}

TEST(Triangulation, BothMethodsAgreeWhenFixated) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> x(-300, 300), z(150, 1500);
  for (int i = 0; i < 100; ++i) {
    const HeadKinematics head(100);
    const cv::Vec3d p{x(rng), 0, z(rng)};
    // Pan and tilt held at zero: the eyes alone fixate, with asymmetric signed angles.
    const auto a = head.vergeOn(p, 0, 0);
    ASSERT_TRUE(a);
    const auto axes = fixationPoint(head, *a);
    const auto seed = seedDepthFromVergence(100, a->left_deg, a->right_deg);
    ASSERT_TRUE(axes && seed);
    EXPECT_NEAR(axes->depth_mm, *seed, 1e-6);
    EXPECT_NEAR(axes->depth_mm, p[2], 1e-6);
  }
}

TEST(Triangulation, ParallelRaysHaveNoAnswer) {
  const HeadKinematics head(100);
  EXPECT_FALSE(fixationPoint(head, {0, 0, 0, 0}));
  EXPECT_FALSE(fixationPoint(head, {0, 0, -2, -2}));
}

TEST(VergenceStep, CorrectionCentresTheFaceAndEqualsTheSeedsForm) {
  const HeadKinematics head(100);
  const CameraModel cam = CameraModel::fromFov(640, 480, 75);
  const cv::Vec3d p{80, 0, 700};
  HeadAngles a{0, 0, 1, 1};
  const auto pl = projectInto(head, cam, a, Eye::Left, p);
  const auto pr = projectInto(head, cam, a, Eye::Right, p);
  ASSERT_TRUE(pl && pr);
  a.left_deg += vergenceCorrectionDeg(cam, Eye::Left, *pl);
  a.right_deg += vergenceCorrectionDeg(cam, Eye::Right, *pr);
  EXPECT_NEAR(projectInto(head, cam, a, Eye::Left, p)->x, 320, 1e-6);
  EXPECT_NEAR(projectInto(head, cam, a, Eye::Right, p)->x, 320, 1e-6);
  // The seed's depth-scaled formula is the same angle whatever depth it is given.
  for (double depth : {150.0, 600.0, 1500.0}) {
    EXPECT_NEAR(seedGeometricMagnitudeDeg(depth, 75, 100, 320),
                std::abs(vergenceCorrectionDeg(cam, Eye::Left, {420, 240})), 1e-9);
  }
}

TEST(Uncertainty, GrowsWithTheSquareOfDepth) {
  DepthUncertaintyInputs in{500, 100, 417, 1.0, 1.0 / 44.8};
  const double near = depthUncertaintyMm(in);
  in.depth_mm = 1000;
  EXPECT_NEAR(depthUncertaintyMm(in) / near, 4.0, 1e-9);
  // One pixel at 1500 mm on a 100 mm baseline is several centimetres (the issue: about 5 cm).
  EXPECT_NEAR(depthSensitivityMmPerRad(1500, 100) / 417.0, 54, 1);
  in.baseline_mm = 250;
  EXPECT_LT(depthUncertaintyMm(in), near * 4);
}

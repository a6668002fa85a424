// The known-distance fit on synthetic samples: a head whose joints and cameras differ from the
// configuration, seen at known places; the fit must recover what depth depends on.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <optional>
#include <random>

#include "vergence/calibration/known_distance_fit.hpp"
#include "vergence/control/aim.hpp"
#include "vergence/geometry/triangulation.hpp"
#include "vergence/geometry/vergence_step.hpp"

namespace vergence::calibration {
namespace {

constexpr double kDeg = M_PI / 180.0;

struct TrueHead {
  control::ControlContext nominal;  // what the configuration says
  control::ControlContext truth;    // what the head is
};

TrueHead makeHead(double baseline_mm = 100) {
  Config config;
  config.rig.baseline_mm = baseline_mm;
  TrueHead h;
  h.nominal = control::ControlContext::fromConfig(config);
  geometry::HeadCalibration truth;
  truth.joints[static_cast<int>(Joint::Left)] = {0.41, 1.015};
  truth.joints[static_cast<int>(Joint::Right)] = {-0.33, 0.984};
  truth.joints[static_cast<int>(Joint::Tilt)] = {0.22, 1.0};
  truth.joints[static_cast<int>(Joint::Pan)] = {0.0, 1.0};
  // Lenses: other focal lengths, principal points off the centre, a little distortion.
  truth.cameras[0] = CameraCalibration{405, 405, 326.0, 236.5, {0.04, -0.01, 0, 0}};
  truth.cameras[1] = CameraCalibration{430, 430, 315.5, 243.0, {-0.03, 0.02, 0, 0}};
  h.truth = control::ControlContext::fromConfig(config, 0, 0, truth);
  return h;
}

// Where a converged loop leaves the head for a face at `point`: the spot of the face it holds
// (wherever it first saw the face, a few mm from its centre) on each eye's nominal image
// centre, to a servo step (it steers by the nominal camera until the image says it is there).
// The samples: that spot as the true head sees it, and the detector's box centre (the face's
// centre, with a pixel of jitter).
CalibrationSample observe(const TrueHead& h, const cv::Vec3d& point, std::mt19937& rng,
                          double noise_px = 0.05, double spot_mm = 8.0,
                          std::optional<double> pan_step_deg = std::nullopt) {
  std::normal_distribution<double> noise(0, noise_px), box_noise(0, 0.4), spot(0, spot_mm);
  // The face is a board facing the head: the held spot lies across the line of sight.
  cv::Vec3d across(point[2], 0, -point[0]);
  across /= cv::norm(across);
  const cv::Vec3d held = point + spot(rng) * across + cv::Vec3d(0, spot(rng), 0);
  auto angles = control::aimAt(h.nominal, held, {});
  EXPECT_TRUE(angles);
  // A pan step: the neck turned from there, the eyes verged back onto the spot.
  if (pan_step_deg) angles = h.nominal.head.vergeOn(held, angles->pan_deg + *pan_step_deg, angles->tilt_deg);
  EXPECT_TRUE(angles);
  CalibrationSample s;
  s.point_mm = point;
  s.straight_ahead = !pan_step_deg;
  static int next_group = 0;  // each observation holds its own spot of the face
  s.group = next_group++;
  for (Joint j : kAllJoints) {
    const double a = j == Joint::Pan ? angles->pan_deg : j == Joint::Tilt ? angles->tilt_deg
                   : j == Joint::Left ? angles->left_deg : angles->right_deg;
    s.targets[static_cast<int>(j)] = h.nominal.clampedPositionOf(j, a);
  }
  const auto seen = [&](int e, const cv::Vec3d& p) {
    const auto eye = static_cast<geometry::Eye>(e);
    const geometry::HeadAngles physical = h.truth.anglesOf(s.targets);
    return *h.truth.camera(eye).project(h.truth.head.eyePose(physical, eye).toLocal(p));
  };
  for (int iteration = 0; iteration < 4; ++iteration) {
    for (int e = 0; e < 2; ++e) {
      const Joint joint = e == 0 ? Joint::Left : Joint::Right;
      const auto eye = static_cast<geometry::Eye>(e);
      const double correction = geometry::vergenceCorrectionDeg(h.nominal.camera(eye), eye, seen(e, held));
      const int i = static_cast<int>(joint);
      s.targets[i] = h.nominal.clampedPositionOf(joint, h.nominal.angleOf(joint, s.targets[i]) + correction);
    }
    const double vertical = 0.5 * (h.nominal.camera(geometry::Eye::Left).verticalAngle(seen(0, held)) +
                                   h.nominal.camera(geometry::Eye::Right).verticalAngle(seen(1, held)));
    const int t = static_cast<int>(Joint::Tilt);
    s.targets[t] = h.nominal.clampedPositionOf(Joint::Tilt, h.nominal.angleOf(Joint::Tilt, s.targets[t]) - vertical / kDeg);
  }
  for (int e = 0; e < 2; ++e) {
    s.centres[e] = seen(e, held) + cv::Point2d(noise(rng), noise(rng));
    s.spread_px[e] = noise_px * std::sqrt(8.0);
    s.box_centres[e] = seen(e, point) + cv::Point2d(box_noise(rng), box_noise(rng));
    s.box_spread_px[e] = 1.2;
  }
  s.frames = 8;
  return s;
}

// Where the fitted head triangulates a face that the true head sees at `point`.
cv::Vec3d readPoint(const control::ControlContext& model, const TrueHead& h, const cv::Vec3d& point,
                    std::optional<double> neck_off_deg = std::nullopt) {
  std::mt19937 rng(99);
  const CalibrationSample s = observe(h, point, rng, 0.0, 1e-9, neck_off_deg);
  const auto hit = geometry::triangulateRays(model.head, model.anglesOf(s.targets),
                                             model.camera(geometry::Eye::Left).pixelToRay(s.centres[0]),
                                             model.camera(geometry::Eye::Right).pixelToRay(s.centres[1]));
  return hit ? hit->point_mm : cv::Vec3d(std::nan(""), 0, 0);
}

double readDepth(const control::ControlContext& model, const TrueHead& h, const cv::Vec3d& point,
                 std::optional<double> neck_off_deg = std::nullopt) {
  return readPoint(model, h, point, neck_off_deg)[2];
}

control::ControlContext applied(const control::ControlContext& nominal, const KnownDistanceFit& fit) {
  control::ControlContext c = nominal;
  c.joints = fit.calibration.joints;
  for (int e = 0; e < 2; ++e) {
    c.cameras[e] = geometry::CameraModel::fromCalibration(c.cameras[e].width(), c.cameras[e].height(),
                                                          *fit.calibration.cameras[e]);
  }
  return c;
}

TEST(KnownDistanceFit, ThreeDistancesRecoverTheVergenceAndTheDepth) {
  const TrueHead h = makeHead();
  std::mt19937 rng(1);
  std::vector<CalibrationSample> samples;
  for (double d : {220.0, 450.0, 1100.0}) samples.push_back(observe(h, {0, 0, d}, rng));
  const KnownDistanceFit fit = fitKnownDistances(h.nominal, samples);
  EXPECT_EQ(fit.distances, 3);
  EXPECT_LT(fit.rms_px, 0.2);
  const control::ControlContext model = applied(h.nominal, fit);
  // Uncalibrated, the head reads far off; calibrated, within 0.3 % over the seed's range
  // (three samples with 0.05 px of noise in each eye's face point).
  EXPECT_GT(std::abs(readDepth(h.nominal, h, {0, 0, 1500}) - 1500), 100);
  for (double d : {150.0, 300.0, 600.0, 900.0, 1500.0}) {
    EXPECT_NEAR(readDepth(model, h, {0, 0, d}), d, 0.003 * d) << d;
  }
  // Each sample's depth residual is small.
  for (double r : fit.residual_mm) EXPECT_LT(std::abs(r), 2.0);
}

TEST(KnownDistanceFit, AtLeastTwoDistinctDistancesAreNeeded) {
  const TrueHead h = makeHead();
  std::mt19937 rng(2);
  std::vector<CalibrationSample> samples;
  EXPECT_THROW(fitKnownDistances(h.nominal, samples), TooFewSamples);
  samples.push_back(observe(h, {0, 0, 400}, rng));
  samples.push_back(observe(h, {0, 0, 400}, rng));
  EXPECT_THROW(fitKnownDistances(h.nominal, samples), TooFewSamples);
  samples.push_back(observe(h, {0, 0, 800}, rng));
  EXPECT_NO_THROW(fitKnownDistances(h.nominal, samples));
}

TEST(KnownDistanceFit, FromFiveSamplesAWrongOneIsDropped) {
  const TrueHead h = makeHead();
  std::mt19937 rng(3);
  std::vector<CalibrationSample> samples;
  for (double d : {200.0, 300.0, 500.0, 800.0, 1200.0}) samples.push_back(observe(h, {0, 0, d}, rng));
  samples[2].point_mm = {0, 0, 650};  // the face was not where the operator said
  const KnownDistanceFit fit = fitKnownDistances(h.nominal, samples);
  ASSERT_TRUE(fit.dropped);
  EXPECT_EQ(*fit.dropped, 2u);
  const control::ControlContext model = applied(h.nominal, fit);
  EXPECT_NEAR(readDepth(model, h, {0, 0, 1000}), 1000, 2.0);
}

TEST(KnownDistanceFit, WhatTheSamplesCannotTellStaysNominalAndSaysSo) {
  const TrueHead h = makeHead();
  std::mt19937 rng(4);
  std::vector<CalibrationSample> samples;
  for (double d : {250.0, 700.0}) samples.push_back(observe(h, {0, 0, d}, rng));
  const KnownDistanceFit fit = fitKnownDistances(h.nominal, samples);
  for (const FittedParameter& p : fit.parameters) {
    if (p.name == "pan.scale" || p.name == "tilt.scale" || p.name == "optical_centre_ahead_mm") {
      EXPECT_FALSE(p.fitted) << p.name;
      EXPECT_EQ(p.value, p.nominal) << p.name;
    }
    if (p.name == "left.offset_deg" || p.name == "right.scale") {
      EXPECT_TRUE(p.fitted) << p.name;
      EXPECT_GT(p.sigma, 0) << p.name;
    }
  }
}

// Samples straight ahead turn both eyes alike, so they tell only the sum of the eyes' scales;
// a neck turned either way with the eyes turned back on the same spot tells each. The neck's
// own offset stays nominal: turned by p with the eyes turned back by p, the head looks where
// a straight one does (free, it ran to 10 deg on seed-like simulated heads).
TEST(KnownDistanceFit, PanStepsTellTheEyesScalesApart) {
  const TrueHead h = makeHead();
  std::mt19937 rng(6);
  std::vector<CalibrationSample> samples;
  for (double d : {300.0, 600.0, 1000.0, 1500.0}) {
    // The steps hold the fixation's spot of the face (here its centre): one group.
    const CalibrationSample fixation = observe(h, {0, 0, d}, rng, 0.05, 1e-9);
    samples.push_back(fixation);
    for (double step : {4.0, -4.0}) {
      samples.push_back(observe(h, {0, 0, d}, rng, 0.05, 1e-9, step));
      samples.back().group = fixation.group;
    }
  }
  const KnownDistanceFit fit = fitKnownDistances(h.nominal, samples);
  for (const FittedParameter& p : fit.parameters) {
    if (p.name == "left.scale") {
      EXPECT_NEAR(p.value, 1.015, 0.003);
    } else if (p.name == "right.scale") {
      EXPECT_NEAR(p.value, 0.984, 0.003);
    } else if (p.name == "pan.scale") {
      EXPECT_TRUE(p.fitted);
    } else if (p.name == "pan.offset_deg") {
      EXPECT_FALSE(p.fitted);
    }
  }
  // With the eyes turned unequally (the neck held up to a deadband off, 0.36 deg), the depth
  // is still right.
  const control::ControlContext model = applied(h.nominal, fit);
  for (double neck : {-0.4, 0.0, 0.4}) {
    EXPECT_NEAR(readDepth(model, h, {0, 0, 1200}, neck), 1200, 0.002 * 1200) << neck;
  }
}

TEST(KnownDistanceFit, OffAxisSamplesFitThePan) {
  const TrueHead h = [] {
    TrueHead head = makeHead();
    geometry::HeadCalibration truth;
    for (Joint j : kAllJoints) truth.joints[static_cast<int>(j)] = head.truth.joints[static_cast<int>(j)];
    truth.joints[static_cast<int>(Joint::Pan)] = {0.3, 1.03};
    for (int e = 0; e < 2; ++e) {
      const auto& c = head.truth.cameras[e];
      truth.cameras[e] = CameraCalibration{c.fx(), c.fy(), c.cx(), c.cy(), c.distortion()};
    }
    Config config;
    head.truth = control::ControlContext::fromConfig(config, 0, 0, truth);
    return head;
  }();
  std::mt19937 rng(5);
  std::vector<CalibrationSample> samples;
  for (const cv::Vec3d& p : {cv::Vec3d(0, 0, 300), cv::Vec3d(0, 0, 900), cv::Vec3d(-350, 0, 700),
                             cv::Vec3d(350, 0, 700), cv::Vec3d(250, -80, 450)}) {
    samples.push_back(observe(h, p, rng));
  }
  const KnownDistanceFit fit = fitKnownDistances(h.nominal, samples);
  for (const FittedParameter& p : fit.parameters) {
    if (p.name == "pan.scale") {
      EXPECT_TRUE(p.fitted);
      EXPECT_NEAR(p.value, 1.03, 0.01);
    }
  }
  const control::ControlContext model = applied(h.nominal, fit);
  const cv::Vec3d error = readPoint(model, h, {200, 0, 800}) - cv::Vec3d(200, 0, 800);
  EXPECT_LT(cv::norm(error), 1.5);
}

}  // namespace
}  // namespace vergence::calibration

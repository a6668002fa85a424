// Placing a moving frame's exposure within a learnt latency's window by where its view stands
// against a reference frame (loop/exposure_resolver.hpp): on a synthetic camera whose images
// are the settle model's own view of a textured wall, so the truth is known to the millisecond.
#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "vergence/control/settle_model.hpp"
#include "vergence/loop/exposure_resolver.hpp"
#include "vergence/loop/view_motion.hpp"

namespace vergence::loop {
namespace {

constexpr double kFx = 417;
constexpr double kStepS = 1.000;  // the pan's step goes out then
constexpr double kStepDeg = 3.0;  // 22 px at kFx

// A wall of blobs, wide enough for the view to turn across it.
cv::Mat wall() {
  cv::Mat w(1000, 1400, CV_8UC3, cv::Scalar(110, 110, 110));
  cv::RNG rng(11);
  for (int i = 0; i < 900; ++i) {
    const cv::Point p(rng.uniform(0, w.cols), rng.uniform(0, w.rows));
    cv::circle(w, p, rng.uniform(3, 35),
               cv::Scalar(rng.uniform(0, 255), rng.uniform(0, 255), rng.uniform(0, 255)), cv::FILLED);
  }
  cv::GaussianBlur(w, w, {0, 0}, 1.2);
  return w;
}

struct StepHead {
  ServosConfig servos = defaultServos();
  control::SettleModel settle{servos, 0.0};
  cv::Mat room = wall();
  rig::JointPositions targets{5984, 5984, 5984, 5984};

  StepHead() {
    settle.reset(targets, -10);
    targets[static_cast<int>(Joint::Pan)] += static_cast<int>(std::lround(
        kStepDeg * servos.joint(Joint::Pan).direction * servos.joint(Joint::Pan).qus_per_degree));
    settle.commanded(targets, kStepS);
  }
  // The left eye's frame exposed at `t`: the wall's content where the view then puts it.
  rig::Frame frameAt(double t, cv::Point2d extra_px = {}) const {
    const cv::Point2d content = contentShiftPx(viewDirectionDeg(0, t, settle, servos), kFx) + extra_px;
    const cv::Mat m = (cv::Mat_<double>(2, 3) << 1, 0, 380 - content.x, 0, 1, 260 - content.y);
    rig::Frame f;
    cv::warpAffine(room, f.image, m, {640, 480}, cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                   cv::BORDER_REFLECT);
    f.timestamp_source = rig::TimestampSource::Arrival;
    return f;
  }
  double travelEnd() const {
    for (double t = kStepS; t < kStepS + 0.2; t += 0.0005) {
      if (settle.spreadQus(Joint::Pan, t, t + 0.2) < 0.5) return t;
    }
    return kStepS + 0.2;
  }
};

// A window of a frame period and more either side of `centre`, as a learnt latency leaves it.
rig::ExposureEstimate windowAround(double centre) { return {centre, 0.021}; }

ResolvedExposure resolveAt(ExposureResolver& resolver, const StepHead& head, double exposure_s,
                           rig::ExposureEstimate window, cv::Point2d extra_px = {}) {
  return resolver.resolve(0, head.frameAt(exposure_s, extra_px), window, true, true, head.settle,
                          head.servos, kFx);
}

TEST(ExposureResolver, PlacesAMovingFrameOnTheSideOfTheStepItsImageShows) {
  const StepHead head;
  const double end = head.travelEnd();
  ASSERT_LT(end - kStepS, 0.012) << "the step must fit well inside the window";
  for (const double exposure : {kStepS - 0.012, end + 0.010}) {
    ExposureResolver resolver;
    // The reference: a frame at rest, whose view is known.
    const ResolvedExposure rest =
        resolver.resolve(0, head.frameAt(0.9), windowAround(0.9), true, false, head.settle,
                         head.servos, kFx);
    EXPECT_FALSE(rest.narrowed);
    // The window, centred on the step, holds both sides of it.
    const rig::ExposureEstimate window = windowAround(kStepS + 0.004);
    const ResolvedExposure placed = resolveAt(resolver, head, exposure, window);
    ASSERT_TRUE(placed.narrowed) << exposure;
    EXPECT_TRUE(placed.verified) << exposure;
    const double from = placed.estimate.timestamp_s - placed.estimate.uncertainty_s;
    const double to = placed.estimate.timestamp_s + placed.estimate.uncertainty_s;
    EXPECT_LE(from, exposure + 1e-3) << "the truth stays inside";
    EXPECT_GE(to, exposure - 1e-3);
    EXPECT_GE(from, window.timestamp_s - window.uncertainty_s - 1e-9) << "and inside the window";
    EXPECT_LE(to, window.timestamp_s + window.uncertainty_s + 1e-9);
    // Narrowed to one side: the pan barely moves within it (the whole window holds 134 qus).
    EXPECT_GT(head.settle.spreadQus(Joint::Pan, window.timestamp_s - window.uncertainty_s,
                                    window.timestamp_s + window.uncertainty_s),
              100);
    EXPECT_LT(head.settle.spreadQus(Joint::Pan, from, to), 15) << exposure;
  }
}

TEST(ExposureResolver, AFrameNoOffsetExplainsKeepsItsWholeWindow) {
  const StepHead head;
  ExposureResolver resolver;
  resolver.resolve(0, head.frameAt(0.9), windowAround(0.9), true, false, head.settle, head.servos,
                   kFx);
  // 30 px down: the step turns the view across only, so no offset predicts this.
  const rig::ExposureEstimate window = windowAround(kStepS + 0.004);
  const ResolvedExposure r = resolveAt(resolver, head, head.travelEnd() + 0.01, window, {0, 30});
  EXPECT_FALSE(r.narrowed);
  EXPECT_FALSE(r.verified);
  EXPECT_DOUBLE_EQ(r.estimate.timestamp_s, window.timestamp_s);
  EXPECT_DOUBLE_EQ(r.estimate.uncertainty_s, window.uncertainty_s);
}

TEST(ExposureResolver, NothingIsNarrowedWithoutALearntWindowOrAReference) {
  const StepHead head;
  ExposureResolver resolver;
  const rig::ExposureEstimate window = windowAround(kStepS + 0.004);
  // No reference yet.
  EXPECT_FALSE(resolveAt(resolver, head, kStepS + 0.015, window).narrowed);
  // A window that is not a learnt latency's (exact stamps, a told latency) is left alone.
  ExposureResolver told;
  told.resolve(0, head.frameAt(0.9), windowAround(0.9), false, false, head.settle, head.servos,
               kFx);
  const ResolvedExposure r = told.resolve(0, head.frameAt(kStepS + 0.015), window, false, true,
                                          head.settle, head.servos, kFx);
  EXPECT_FALSE(r.narrowed);
  EXPECT_FALSE(r.dated_s);
}

// Frames at the same phase of the frame clock, each after its own step: once enough agree,
// every frame of the camera is dated at the vote's centre, the ones that decide nothing too,
// and the date holds still from frame to frame.
TEST(ExposureResolver, DecidedFramesAgreeOnWhenTheCameraExposes) {
  ServosConfig servos = defaultServos();
  control::SettleModel settle(servos, 0.0);
  rig::JointPositions targets{5984, 5984, 5984, 5984};
  settle.reset(targets, -10);
  const StepHead texture;  // for its wall and framing
  const auto frameAt = [&](double t) {
    const cv::Point2d content = contentShiftPx(viewDirectionDeg(0, t, settle, servos), kFx);
    const cv::Mat m = (cv::Mat_<double>(2, 3) << 1, 0, 380 - content.x, 0, 1, 260 - content.y);
    rig::Frame f;
    cv::warpAffine(texture.room, f.image, m, {640, 480}, cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                   cv::BORDER_REFLECT);
    return f;
  };
  ExposureResolver resolver;
  const double period = 1.0 / 30, truth_offset = -0.006;  // exposed 6 ms before the centre
  resolver.resolve(0, frameAt(0.5), {0.5 - truth_offset, 0.021}, true, false, settle, servos, kFx);
  std::optional<double> dated_offset;  // the date, from each frame's window centre
  for (int i = 0; i < 12; ++i) {
    const double exposure = 0.6 + i * period;
    const rig::ExposureEstimate window{exposure - truth_offset, 0.021};
    // A pan step of 1.5 degrees 8 ms before each exposure (the loop's command, a frame late).
    targets[static_cast<int>(Joint::Pan)] += 67 * (i % 6 < 3 ? 1 : -1);
    settle.commanded(targets, exposure - 0.008);
    const ResolvedExposure r =
        resolver.resolve(0, frameAt(exposure), window, true, true, settle, servos, kFx);
    EXPECT_TRUE(r.narrowed) << i;
    if (i < 6) continue;  // the vote needs five
    ASSERT_TRUE(r.dated_s) << i;
    // Every frame shows only that it came after its step: the date is somewhere after the
    // step and within the window, the same offset on every frame.
    const double offset = *r.dated_s - window.timestamp_s;
    if (!dated_offset) dated_offset = offset;
    EXPECT_NEAR(offset, *dated_offset, 1e-9) << i;
    EXPECT_GT(*r.dated_s, exposure - 0.008) << i;
    EXPECT_LE(offset, window.uncertainty_s) << i;
  }
  ASSERT_TRUE(dated_offset);
  // A frame with no step in its window decides nothing, and is dated all the same.
  const double still = 0.6 + 12 * period + 0.2;
  const rig::ExposureEstimate window{still - truth_offset, 0.021};
  const ResolvedExposure r =
      resolver.resolve(0, frameAt(still), window, true, true, settle, servos, kFx);
  ASSERT_TRUE(r.dated_s);
  EXPECT_NEAR(*r.dated_s - window.timestamp_s, *dated_offset, 1e-9);
}

}  // namespace
}  // namespace vergence::loop

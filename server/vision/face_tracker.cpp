// One eye's face track: Kalman-predicted search window, full-frame fallback.
#include "vergence/vision/face_tracker.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace vergence::vision {

namespace {
// The face size searched around a prediction: at most this share of it either way.
constexpr double kMaxSizeSpread = 0.35;
// The detector's default scale factor: one step of its image pyramid.
constexpr double kScaleStep = 1.1;

double elapsedMs(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since)
      .count();
}
}  // namespace

FaceTracker::FaceTracker(const DetectorConfig& config, int lost_after_frames)
    : detector_(config), lost_after_frames_(std::max(1, lost_after_frames)) {}

std::optional<FacePrediction> FaceTracker::prediction() const {
  if (!kalman_.initialised()) return std::nullopt;
  return FacePrediction{kalman_.centre(), kalman_.size(), kalman_.centreSigma(),
                        kalman_.sizeSigma()};
}

cv::Rect FaceTracker::windowFor(const FacePrediction& p, cv::Size frame) {
  // The whole face must fit: half its largest plausible size plus three sigmas of position,
  // and a margin for the detector's box jitter.
  // A slow cycle (a loaded machine) lets the uncertainty grow large; beyond a face's size
  // either way the window costs almost a full-frame search, and the fallback is there anyway.
  const double half_face = 0.5 * (p.size + std::min(3 * p.size_sigma, kMaxSizeSpread * p.size)) * 1.2;
  // Clamped: a track coasting for long has a huge uncertainty, and a frame is all there is.
  const double limit = 2.0 * std::max(frame.width, frame.height);
  const double hx = std::min(limit, half_face + std::min(3 * p.centre_sigma.x, 2 * p.size) + 6);
  const double hy = std::min(limit, half_face + std::min(3 * p.centre_sigma.y, 2 * p.size) + 6);
  const cv::Point2d c(std::clamp(p.centre.x, -limit, limit), std::clamp(p.centre.y, -limit, limit));
  const cv::Rect window(static_cast<int>(std::floor(c.x - hx)), static_cast<int>(std::floor(c.y - hy)),
                        static_cast<int>(std::ceil(2 * hx)), static_cast<int>(std::ceil(2 * hy)));
  return window & cv::Rect(0, 0, frame.width, frame.height);
}

std::pair<int, int> FaceTracker::sizeRangeFor(const FacePrediction& p) {
  // Matching scales only: three sigmas and one scale step of the detector (10 %) beyond them.
  // The smallest size sets the cost (the detector scans its finest scale at the most
  // positions), so a generous factor here multiplies the whole search, not only the edge.
  const double spread = std::min(3 * p.size_sigma, kMaxSizeSpread * p.size);
  const int low = static_cast<int>(std::floor(std::max(1.0, (p.size - spread) / kScaleStep)));
  const int high = static_cast<int>(std::ceil(std::min(1e5, (p.size + spread) * kScaleStep)));
  return {low, high};
}

EyeSearch FaceTracker::search(const cv::Mat& gray, double time_s) {
  EyeSearch result;
  const auto start = std::chrono::steady_clock::now();
  time_s_ = time_s;
  kalman_.predictTo(time_s);
  if (auto p = prediction(); p && detector_.config().tracking) {
    const cv::Rect window = windowFor(*p, gray.size());
    const auto [low, high] = sizeRangeFor(*p);
    result.window = window;
    result.candidates = detector_.detectInWindow(gray, window, low, high);
    result.tracked = !result.candidates.empty();
  }
  if (result.candidates.empty()) result.candidates = detector_.detectFull(gray);
  result.detect_ms = elapsedMs(start);
  return result;
}

void FaceTracker::accept(const std::optional<cv::Rect2d>& box) {
  if (!box) {
    if (++misses_ >= lost_after_frames_) reset();
    return;
  }
  misses_ = 0;
  const cv::Point2d centre(box->x + box->width / 2, box->y + box->height / 2);
  const double size = 0.5 * (box->width + box->height);
  const bool jumped = kalman_.initialised() && cv::norm(centre - kalman_.centre()) >
                                                   4 * cv::norm(kalman_.centreSigma()) + size;
  // A face far from the prediction is a new track (the target jumped), not a fast one.
  if (!kalman_.initialised() || jumped) {
    kalman_.initialise(centre, size, time_s_);
  } else {
    kalman_.correct(centre, size);
  }
}

void FaceTracker::shift(cv::Point2d delta_px, double sigma_px) { kalman_.shift(delta_px, sigma_px); }

void FaceTracker::reset() {
  kalman_ = FaceKalman();
  misses_ = 0;
}

}  // namespace vergence::vision

// A moving frame's exposure placed by where its view stands against a reference frame.
#include "vergence/loop/exposure_resolver.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "vergence/loop/view_motion.hpp"

namespace vergence::loop {

ExposureResolver::ExposureResolver(ExposureResolverOptions options) : options_(options) {}

void ExposureResolver::forget() {
  for (int eye = 0; eye < 2; ++eye) {
    reference_[eye].reset();
    votes_[eye].clear();
    vote_window_s_[eye] = -1;
    agreed_[eye].reset();
  }
}

std::optional<std::pair<double, double>> ExposureResolver::agreedOffsets(int eye) const {
  return agreed_[eye];
}

// The vote's answer as offsets from the window's centre; the last one stands while a new
// frame's bound leaves the vote short of a majority, so that the dating does not jump.
void ExposureResolver::updateAgreed(int eye) {
  const std::optional<LatencyConsensus> c = votes_[eye].consensus();
  if (!c || vote_window_s_[eye] < 0) return;
  agreed_[eye] = std::make_pair(c->low_s - vote_window_s_[eye], c->latency_s - vote_window_s_[eye]);
}

ExposureResolver::Verdict ExposureResolver::decide(const ViewProfile& now,
                                                   const Reference& reference, int eye,
                                                   rig::ExposureEstimate window,
                                                   const control::SettleModel& settle,
                                                   const ServosConfig& servos, double fx,
                                                   int width) {
  // Where each offset puts the view against the reference's, and whether they disagree at all.
  const int steps = static_cast<int>(std::floor(2 * window.uncertainty_s / options_.step_s));
  std::vector<double> offsets;
  std::vector<cv::Point2d> predicted;
  offsets.reserve(steps + 1);
  predicted.reserve(steps + 1);
  double spread_px = 0, reach_px = 0;
  for (int i = 0; i <= steps; ++i) {
    const double d = -window.uncertainty_s + i * options_.step_s;
    offsets.push_back(d);
    predicted.push_back(contentShiftPx(
        viewDirectionDeg(eye, window.timestamp_s + d, settle, servos) - reference.view_deg, fx));
    spread_px = std::max(spread_px, cv::norm(predicted.back() - predicted.front()));
    reach_px = std::max(reach_px, cv::norm(predicted.back()));
  }
  if (spread_px <= options_.match_px) return {};  // nothing in the window to tell apart
  if (reach_px > options_.reach_share * width) return {};  // too far from the reference to match

  const cv::Point2d measured = profileShift(reference.profile, now, reach_px + 20);
  double best_px = 1e9;
  for (const cv::Point2d& p : predicted) best_px = std::min(best_px, cv::norm(measured - p));
  // A scale error of the head's (uncalibrated qus per degree, a lens) grows with the turn.
  if (best_px > options_.worst_px + options_.worst_share * reach_px) {
    return {Verdict::Contradicted, 0, 0};
  }
  double low = 1e9, high = -1e9;
  for (std::size_t i = 0; i < predicted.size(); ++i) {
    if (cv::norm(measured - predicted[i]) > best_px + options_.match_px) continue;
    low = std::min(low, offsets[i]);
    high = std::max(high, offsets[i]);
  }
  if (high - low >= 2 * window.uncertainty_s - options_.step_s) return {};
  // The pose is read at the window's centre: how far its prediction missed the image there.
  const auto centre = static_cast<std::size_t>(
      std::clamp(std::lround((0.5 * (low + high) + window.uncertainty_s) / options_.step_s), 0L,
                 static_cast<long>(predicted.size()) - 1));
  return {Verdict::Placed, low, high, cv::norm(measured - predicted[centre])};
}

ResolvedExposure ExposureResolver::resolve(int eye, const rig::Frame& frame,
                                           rig::ExposureEstimate window, bool learnt, bool moving,
                                           const control::SettleModel& settle,
                                           const ServosConfig& servos, double fx) {
  ResolvedExposure result{window, false, false, std::nullopt};
  if (!learnt || frame.image.empty() || window.uncertainty_s <= options_.step_s) return result;
  // The same offset means the same latency only within one window: a latency learnt afresh
  // moves it, and the frames decided in the old one say nothing of the new.
  if (std::abs(vote_window_s_[eye] - window.uncertainty_s) > 1e-6) {
    votes_[eye].clear();
    vote_window_s_[eye] = window.uncertainty_s;
    agreed_[eye].reset();
  }
  std::optional<Reference>& reference = reference_[eye];
  if (reference && (reference->size != frame.image.size() ||
                    window.timestamp_s - reference->time_s > options_.reference_age_s ||
                    window.timestamp_s <= reference->time_s)) {
    reference.reset();
  }
  std::optional<ViewProfile> now;
  Verdict verdict;
  if (moving && reference) {
    now = viewProfile(frame.image);
    verdict = decide(*now, *reference, eye, window, settle, servos, fx, frame.image.cols);
  }
  std::optional<std::pair<double, double>> own;
  if (verdict.kind == Verdict::Placed) {
    own = std::make_pair(verdict.low_s, verdict.high_s);
    result.verified = true;
    // As a bound above the window's bottom, (low, high] as the vote takes it.
    votes_[eye].add({verdict.low_s + window.uncertainty_s - options_.step_s,
                     verdict.high_s + window.uncertainty_s});
    updateAgreed(eye);
  }
  const std::optional<std::pair<double, double>> agreed = agreedOffsets(eye);
  if (agreed) result.dated_s = window.timestamp_s + 0.5 * (agreed->first + agreed->second);
  // A frame whose view moved as no offset predicts (the face filled it, a horn late) keeps
  // the whole window.
  if (verdict.kind == Verdict::Contradicted) return result;
  std::optional<std::pair<double, double>> placed = own;
  if (agreed) {
    const double low = agreed->first - options_.margin_s, high = agreed->second + options_.margin_s;
    // This frame's own verdict where it agrees with the rest; where it does not, it was
    // measured on this frame and stands.
    if (!own) {
      placed = std::make_pair(low, high);
    } else if (own->first <= high && own->second >= low) {
      placed = std::make_pair(std::max(low, own->first), std::min(high, own->second));
    }
  }
  if (placed) {
    result.estimate.timestamp_s = window.timestamp_s + 0.5 * (placed->first + placed->second);
    result.estimate.uncertainty_s = 0.5 * (placed->second - placed->first);
    result.narrowed = true;
  }

  // The next frames' reference: a frame whose view is known, because the image showed it
  // where the model puts it at the window's centre, or because no joint moves over its window.
  const rig::ExposureEstimate& e = result.estimate;
  const cv::Point2d view = viewDirectionDeg(eye, e.timestamp_s, settle, servos);
  if (!(result.verified && verdict.residual_px <= options_.reference_px)) {
    for (double t = -e.uncertainty_s; t <= e.uncertainty_s + 1e-9; t += options_.step_s) {
      const cv::Point2d shift =
          contentShiftPx(viewDirectionDeg(eye, e.timestamp_s + t, settle, servos) - view, fx);
      if (cv::norm(shift) > options_.reference_px) return result;
    }
  }
  if (!now) now = viewProfile(frame.image);
  reference = Reference{std::move(*now), view, frame.image.size(), e.timestamp_s};
  return result;
}

}  // namespace vergence::loop

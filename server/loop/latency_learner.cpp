// Latency experiments on the head's own moves.
#include "vergence/loop/latency_learner.hpp"

#include <cmath>

#include "vergence/loop/view_motion.hpp"

namespace vergence::loop {

LatencyLearner::LatencyLearner(LatencyLearnerOptions options) : options_(options) {}

LatencyLearner::ViewMove LatencyLearner::viewMove(int eye, double time_s,
                                                  const control::SettleModel& settle,
                                                  const ServosConfig& servos, double fx, double px) {
  ViewMove move;
  move.shift_px = modelledViewShiftPx(eye, time_s, time_s + control::SettleModel::kHistoryS / 2,
                                      settle, servos, fx);
  if (cv::norm(move.shift_px) < px) return move;
  // The model's profile, a millisecond at a time: servos take tens of milliseconds at most.
  for (double t = 0; t <= 0.5; t += 0.001) {
    if (cv::norm(modelledViewShiftPx(eye, time_s, time_s + t, settle, servos, fx)) >= px) {
      move.onset_s = time_s + t;
      break;
    }
  }
  return move;
}

void LatencyLearner::observe(const rig::StereoFrame& frame, const std::array<double, 2>& applied_s) {
  const std::array<const rig::Frame*, 2> eyes{&frame.left, &frame.right};
  for (int eye = 0; eye < 2; ++eye) {
    const rig::Frame& f = *eyes[eye];
    newest_.image[eye] = f.image;
    Experiment& x = experiments_[eye];
    if (!x.active || f.image.empty() || f.arrival_s <= x.command_s) continue;
    if (f.arrival_s - x.command_s > options_.timeout_s) {
      x.active = false;  // the horn never moved the view: nothing learnt
      continue;
    }
    const ViewProfile now = viewProfile(f.image);
    if (now.across.size() != x.reference.across.size() || now.down.size() != x.reference.down.size()) {
      x.active = false;
      continue;
    }
    // Far enough to find the whole move, and a frame's worth of a moving face beyond it.
    const cv::Point2d shift = profileShift(x.reference, now, cv::norm(x.expected_px) + 20);
    const double raw_s = f.timestamp_s + applied_s[eye];
    // How much of the predicted move the image shows, along the predicted way.
    const double along = shift.dot(x.expected_px) / x.expected_px.dot(x.expected_px);
    const double shift_px = cv::norm(shift);
    if (shift_px < options_.still_px) {
      x.low_s = std::max(x.low_s, raw_s - x.onset_s);
      continue;
    }
    if (along < options_.moved_fraction) continue;  // neither: no bound from this frame
    // The first frame that moved: exposed after the onset, so late by at most this much.
    x.active = false;
    votes_[eye].add({x.low_s, raw_s - x.onset_s});
    const auto consensus = votes_[eye].consensus();
    if (consensus && (!applied_[eye] || std::abs(consensus->latency_s - *applied_[eye]) > options_.reapply_s)) {
      update_[eye] = consensus->latency_s;
    }
  }
  newest_.valid = !frame.left.image.empty() && !frame.right.image.empty();
}

void LatencyLearner::commanded(double time_s, const control::SettleModel& settle,
                               const ServosConfig& servos, const std::array<double, 2>& fx,
                               const std::array<bool, 2>& learn, bool reference_at_rest) {
  for (int eye = 0; eye < 2; ++eye) {
    Experiment& x = experiments_[eye];
    const ViewMove move = viewMove(eye, time_s, settle, servos, fx[eye], options_.still_px);
    if (cv::norm(move.shift_px) < options_.still_px) continue;  // this view does not change
    // A second move before the first showed: the first frame that moves may be either's.
    x.active = false;
    if (cv::norm(move.shift_px) < options_.min_view_px) continue;  // too small to time
    if (!learn[eye] || !reference_at_rest || !newest_.valid || !move.onset_s) continue;
    x.active = true;
    x.command_s = time_s;
    x.onset_s = *move.onset_s + options_.dead_time_s;
    x.low_s = -1e9;
    x.expected_px = move.shift_px;
    x.reference = viewProfile(newest_.image[eye]);
  }
}

std::optional<double> LatencyLearner::takeUpdate(int eye) {
  std::optional<double> update = update_[eye];
  update_[eye].reset();
  if (update) {
    applied_[eye] = update;
    // Frames stamped before the change and seen after it would be read with the new value.
    experiments_[eye].active = false;
  }
  return update;
}

void LatencyLearner::released(int eye) {
  applied_[eye].reset();
  if (auto c = votes_[eye].consensus()) update_[eye] = c->latency_s;
}

std::optional<double> EyeLatencyLearning::spreadS() const {
  if (!applied_s || !consensus) return std::nullopt;
  return std::max(0.0, *applied_s - consensus->low_s);
}

EyeLatencyLearning LatencyLearner::learning(int eye) const {
  return {votes_[eye].size(), votes_[eye].consensus(), applied_[eye]};
}

}  // namespace vergence::loop

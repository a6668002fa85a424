// The latency most moves agree on.
#include "vergence/loop/latency_vote.hpp"

#include <algorithm>
#include <cmath>

namespace vergence::loop {

LatencyVote::LatencyVote(std::size_t keep, std::size_t min_agreeing, double min_fraction)
    : keep_(std::max<std::size_t>(1, keep)), min_agreeing_(min_agreeing), min_fraction_(min_fraction) {}

void LatencyVote::add(LatencyBound bound) {
  if (!std::isfinite(bound.low_s) || !std::isfinite(bound.high_s) || bound.high_s <= bound.low_s) return;
  // No camera shows a frame before it was exposed: a negative end is a move that started early.
  bound.low_s = std::max(bound.low_s, -1e-3);
  if (bound.high_s <= bound.low_s) return;
  bounds_.push_back(bound);
  while (bounds_.size() > keep_) bounds_.pop_front();
}

std::optional<LatencyConsensus> LatencyVote::consensus() const {
  // Where most bounds overlap, the overlap's top is one of their highs: count, for each high,
  // the bounds that contain it, and take the best (the larger on a tie). A bound is open at its
  // low end by more than rounding: moves at the same phase of the frame clock give one move's
  // high and another's low as the same time, and counted as containing it, a lone move that
  // saw no still frame (its low unbounded) outvoted the rest with a window of no width, below
  // the truth (27.3 ms for a 50 ms camera).
  constexpr double kOpenS = 1e-4;
  std::optional<LatencyConsensus> best;
  for (const LatencyBound& candidate : bounds_) {
    const double h = candidate.high_s;
    LatencyConsensus c;
    c.latency_s = h;
    c.low_s = -1e9;
    c.moves = bounds_.size();
    for (const LatencyBound& b : bounds_) {
      if (b.low_s + kOpenS < h && h <= b.high_s) {
        ++c.agreeing;
        c.low_s = std::max(c.low_s, b.low_s);
      }
    }
    if (!best || c.agreeing > best->agreeing || (c.agreeing == best->agreeing && h > best->latency_s)) {
      best = c;
    }
  }
  if (!best || best->agreeing < min_agreeing_ ||
      static_cast<double>(best->agreeing) < min_fraction_ * static_cast<double>(bounds_.size())) {
    return std::nullopt;
  }
  best->latency_s = std::max(0.0, best->latency_s);
  best->low_s = std::clamp(best->low_s, 0.0, best->latency_s);
  return best;
}

}  // namespace vergence::loop

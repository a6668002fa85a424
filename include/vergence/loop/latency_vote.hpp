// What a camera's latency is, from many moves that each bound it: the frames around a move's
// start say the latency lies between the last frame that still showed the old view and the
// first that showed the new one. One move pins it to a frame period; moves at other phases of
// the frame clock narrow it. A few moves are wrong (the face itself moved and filled the view,
// a frame dropped), so the answer is the value most of them agree on, not their intersection.
#pragma once

#include <cstddef>
#include <deque>
#include <optional>

namespace vergence::loop {

// One move's verdict: the latency lies in (low_s, high_s].
struct LatencyBound {
  double low_s = 0, high_s = 0;
};

struct LatencyConsensus {
  double latency_s = 0;   // the top of what the agreeing moves allow: too long is the safe side
  double low_s = 0;       // the bottom of it
  std::size_t agreeing = 0;
  std::size_t moves = 0;
};

class LatencyVote {
 public:
  // `keep`: the newest bounds kept (a camera's path may change: a new network route, a reopened
  // device); `min_agreeing` and `min_fraction`: how many must agree before there is an answer.
  LatencyVote() : LatencyVote(15, 3, 0.75) {}
  LatencyVote(std::size_t keep, std::size_t min_agreeing, double min_fraction);

  void add(LatencyBound bound);
  void clear() { bounds_.clear(); }
  std::size_t size() const { return bounds_.size(); }
  // nullopt until enough moves agree on one latency.
  std::optional<LatencyConsensus> consensus() const;

 private:
  std::size_t keep_, min_agreeing_;
  double min_fraction_;
  std::deque<LatencyBound> bounds_;
};

}  // namespace vergence::loop

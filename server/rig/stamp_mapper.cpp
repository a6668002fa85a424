// Part stamps onto the rig's clock: the same clock when it agrees, else a learnt offset.
#include "vergence/rig/stamp_mapper.hpp"

#include <algorithm>
#include <cstdio>

namespace vergence::rig {

namespace {
bool plausible(double delay_s) {
  return delay_s >= -StampMapper::kFutureSlackS && delay_s <= StampMapper::kMaxSaneDelayS;
}
}  // namespace

MappedStamp StampMapper::map(double stamp_s, double arrival_s, double wall_minus_rig_s,
                             double monotonic_minus_rig_s) {
  // Our wall clock first: it is what mjpg-streamer's convention names.
  for (const auto& [clock, offset] : {std::pair{StampClock::WallClock, wall_minus_rig_s},
                                      std::pair{StampClock::Monotonic, monotonic_minus_rig_s}}) {
    const double on_rig = stamp_s - offset;
    if (plausible(arrival_s - on_rig)) {
      last_ = clock;
      last_offset_s_ = -offset;
      return {std::min(on_rig, arrival_s), kSameClockUncertaintyS, clock};
    }
  }
  return learnt(stamp_s, arrival_s);
}

MappedStamp StampMapper::learnt(double stamp_s, double arrival_s) {
  const double offset = arrival_s - stamp_s;
  if (!window_.empty() && offset > window_.front().offset_s + kResetAfterS) {
    // Far slower than the fastest delivery seen: a hiccup, or the camera's clock went back.
    if (++above_in_a_row_ >= kResetCount) {
      window_.clear();
      learnt_samples_ = 0;
    }
  } else {
    above_in_a_row_ = 0;
  }
  // A monotonic deque: samples that can never be the minimum again are dropped.
  while (!window_.empty() && window_.back().offset_s >= offset) window_.pop_back();
  window_.push_back({arrival_s, offset});
  while (window_.front().arrival_s < arrival_s - kWindowS) window_.pop_front();
  ++learnt_samples_;
  last_ = StampClock::LearntOffset;
  last_offset_s_ = window_.front().offset_s;
  const double uncertainty = learnt_samples_ >= static_cast<std::uint64_t>(kLearnedAfter) ? kLearntUncertaintyS
                                                                                          : kLearningUncertaintyS;
  return {std::min(stamp_s + last_offset_s_, arrival_s), uncertainty, StampClock::LearntOffset};
}

std::string StampMapper::describe() const {
  char text[160];
  switch (last_) {
    case StampClock::WallClock:
      return "X-Timestamp on our wall clock";
    case StampClock::Monotonic:
      return "X-Timestamp on this machine's monotonic clock";
    case StampClock::LearntOffset:
      std::snprintf(text, sizeof text, "X-Timestamp on the camera's own clock, offset learnt from arrivals (%.3f s)",
                    last_offset_s_);
      return text;
  }
  return "";
}

}  // namespace vergence::rig

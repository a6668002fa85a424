// A network camera's X-Timestamp (mjpg-streamer's convention: seconds, usually the wall clock)
// turned into the rig's clock. A stamp that agrees with our wall clock (the same machine, or
// NTP) is used as it is; one that agrees with this machine's monotonic clock (mjpg-streamer
// passes the V4L2 buffer stamp on) likewise. Otherwise the offset between the camera's clock
// and ours is learnt from the arrivals: a running minimum of arrival minus stamp over a
// window, the fastest delivery, so the clocks may drift; a camera clock stepped back is
// noticed and the offset learnt again. Pure: the caller gives every clock reading.
#pragma once

#include <cstdint>
#include <deque>
#include <string>

namespace vergence::rig {

enum class StampClock { WallClock, Monotonic, LearntOffset };

struct MappedStamp {
  double rig_s = 0;          // the stamp on the rig's clock, never after the arrival
  double uncertainty_s = 0;  // of the mapping alone (the camera's latency comes on top)
  StampClock clock = StampClock::WallClock;
};

class StampMapper {
 public:
  // A stamp this far before its arrival still counts as "the same clock" (a camera's whole
  // pipeline, a network, a loaded machine: frames a second old were seen on one); beyond it,
  // or after the arrival by more than the slack, it is another clock. Taking a late frame on
  // our clock for another clock would call it fresh, the worse mistake, hence the margin.
  static constexpr double kMaxSaneDelayS = 3.0;
  static constexpr double kFutureSlackS = 0.05;  // NTP between two machines, ms apart
  static constexpr double kSameClockUncertaintyS = 0.002;
  static constexpr double kLearntUncertaintyS = 0.01;  // the unknown fastest transit
  static constexpr double kLearningUncertaintyS = 0.05;  // while few arrivals are known
  static constexpr int kLearnedAfter = 30;
  static constexpr double kWindowS = 30.0;
  static constexpr double kResetAfterS = 1.0;  // samples this far above the minimum ...
  static constexpr int kResetCount = 10;       // ... this many times in a row: the clock stepped

  // `stamp_s`: the part's stamp; `arrival_s`: rig clock; `wall_minus_rig_s` and
  // `monotonic_minus_rig_s`: our wall and monotonic clocks minus the rig's, at the arrival.
  MappedStamp map(double stamp_s, double arrival_s, double wall_minus_rig_s, double monotonic_minus_rig_s);

  // For the status: how the last stamp was read, e.g. "X-Timestamp on our wall clock".
  std::string describe() const;

 private:
  struct Sample {
    double arrival_s;
    double offset_s;  // arrival minus stamp
  };
  MappedStamp learnt(double stamp_s, double arrival_s);

  std::deque<Sample> window_;  // increasing offsets: its front is the window's minimum
  std::uint64_t learnt_samples_ = 0;
  int above_in_a_row_ = 0;
  StampClock last_ = StampClock::WallClock;
  double last_offset_s_ = 0;
};

}  // namespace vergence::rig

// X-Timestamp onto the rig's clock: used as it is when it agrees with our wall clock or this
// machine's monotonic clock; otherwise the camera clock's offset is learnt from the fastest
// arrivals, follows a drifting clock, and is learnt again when the camera's clock steps back.
#include <gtest/gtest.h>

#include "vergence/rig/stamp_mapper.hpp"

using namespace vergence::rig;

namespace {
constexpr double kWall = 1765800000.0;  // our wall clock minus the rig's
constexpr double kMono = 0.0;           // SteadyClock is CLOCK_MONOTONIC
}  // namespace

TEST(StampMapper, AStampOnOurWallClockIsUsedAsItIs) {
  StampMapper mapper;
  // Exposed at rig time 100.0, stamped then in wall seconds, arriving 80 ms later.
  const MappedStamp m = mapper.map(kWall + 100.0, 100.08, kWall, kMono);
  EXPECT_EQ(m.clock, StampClock::WallClock);
  EXPECT_NEAR(m.rig_s, 100.0, 1e-6);
  EXPECT_DOUBLE_EQ(m.uncertainty_s, StampMapper::kSameClockUncertaintyS);
  EXPECT_EQ(mapper.describe(), "X-Timestamp on our wall clock");
  // A stamp a few ms in the future (NTP between two machines) is clamped to the arrival.
  EXPECT_DOUBLE_EQ(mapper.map(kWall + 200.01, 200.0, kWall, kMono).rig_s, 200.0);
}

TEST(StampMapper, AStampOnThisMachinesMonotonicClockIsUsedAsItIs) {
  StampMapper mapper;
  // mjpg-streamer on the same machine passing the V4L2 buffer stamp on.
  const MappedStamp m = mapper.map(5000.0, 5000.05, kWall, kMono);
  EXPECT_EQ(m.clock, StampClock::Monotonic);
  EXPECT_NEAR(m.rig_s, 5000.0, 1e-9);
}

TEST(StampMapper, AnotherClocksOffsetIsLearntFromTheFastestArrivals) {
  StampMapper mapper;
  const double camera_ahead = 3600.5;  // the camera's clock is an hour and a bit off ours
  const double transit[] = {0.040, 0.012, 0.030, 0.010, 0.025, 0.018};
  MappedStamp m;
  for (int i = 0; i < 60; ++i) {
    const double exposure = 10.0 + i / 30.0;
    const double stamp = kWall + exposure + camera_ahead;
    m = mapper.map(stamp, exposure + transit[i % 6], kWall, kMono);
    EXPECT_EQ(m.clock, StampClock::LearntOffset);
    if (i == 0) {
      EXPECT_DOUBLE_EQ(m.uncertainty_s, StampMapper::kLearningUncertaintyS);
    }
  }
  // After the fastest delivery (10 ms) has been seen, every frame maps to its exposure plus
  // that 10 ms floor, whatever its own transit was: jitter is gone, the floor is the latency's.
  EXPECT_NEAR(m.rig_s, 10.0 + 59 / 30.0 + 0.010, 1e-6);
  EXPECT_DOUBLE_EQ(m.uncertainty_s, StampMapper::kLearntUncertaintyS);
  EXPECT_NE(mapper.describe().find("offset learnt from arrivals"), std::string::npos);
}

TEST(StampMapper, TheLearntOffsetFollowsADriftingClockAndAStepBack) {
  StampMapper mapper;
  // A camera clock 50000 s off and running 100 ppm slow; every frame takes 5 ms to arrive.
  const auto stamp_of = [](double exposure) { return exposure * (1 - 1e-4) + 50000.0; };
  MappedStamp m;
  double exposure = 0;
  for (int i = 0; i < 3000; ++i) {
    exposure = i * 0.1;
    m = mapper.map(stamp_of(exposure), exposure + 0.005, kWall, kMono);
  }
  // 300 s on, the clocks have drifted 30 ms apart; the 30 s window keeps the error to its
  // share of the drift (3 ms at most).
  EXPECT_NEAR(m.rig_s, exposure + 0.005, 0.0035);
  // One slow frame (a network hiccup) changes nothing.
  m = mapper.map(stamp_of(exposure + 0.1), exposure + 0.1 + 2.0, kWall, kMono);
  EXPECT_NEAR(m.rig_s, exposure + 0.1 + 0.005, 0.0035);
  // The camera's clock steps back 10 s (its NTP caught up): arrivals look 10 s late, and
  // after a few frames the offset is learnt again.
  for (int i = 2; i < StampMapper::kResetCount + 6; ++i) {
    exposure += 0.1;
    m = mapper.map(stamp_of(exposure) - 10.0, exposure + 0.005, kWall, kMono);
  }
  EXPECT_NEAR(m.rig_s, exposure + 0.005, 1e-4);  // the drift over the new window's few frames
}

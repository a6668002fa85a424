// A V4L2 buffer's stamp on the rig's clock: a monotonic driver stamp lands where the frame was
// taken, on a simulated clock as on the steady one, with the camera's latency beyond it; a
// stamp that is not monotonic (or is missing) leaves the arrival.
#include "vergence/rig/v4l2_stamp.hpp"

#include <gtest/gtest.h>
#include <linux/videodev2.h>
#include <time.h>

#include "vergence/rig/clock.hpp"

using namespace vergence::rig;

namespace {
// CLOCK_MONOTONIC `ago_s` seconds before now, as a driver would have stamped a buffer.
timeval monotonicStampAgo(double ago_s) {
  timespec now{};
  ::clock_gettime(CLOCK_MONOTONIC, &now);
  const double at =
      static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec) - ago_s;
  timeval stamp{};
  stamp.tv_sec = static_cast<time_t>(at);
  stamp.tv_usec = static_cast<suseconds_t>((at - static_cast<double>(stamp.tv_sec)) * 1e6);
  return stamp;
}

constexpr std::uint32_t kMonotonic =
    V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC | V4L2_BUF_FLAG_TSTAMP_SRC_SOE;
// A buffer's clock reading and ours a few microseconds apart, plus the timeval's microsecond.
constexpr double kClockReadingS = 1e-3;
}  // namespace

TEST(V4l2Stamp, ATimevalIsSecondsAndMicroseconds) {
  EXPECT_DOUBLE_EQ(timevalSeconds(timeval{12, 345678}), 12.345678);
  EXPECT_DOUBLE_EQ(timevalSeconds(timeval{0, 0}), 0.0);
}

TEST(V4l2Stamp, OnlyTheMonotonicFlagMakesADriverStamp) {
  EXPECT_TRUE(hasMonotonicStamp(V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC));
  EXPECT_TRUE(hasMonotonicStamp(kMonotonic | V4L2_BUF_FLAG_MAPPED | V4L2_BUF_FLAG_DONE));
  EXPECT_FALSE(hasMonotonicStamp(V4L2_BUF_FLAG_TIMESTAMP_UNKNOWN | V4L2_BUF_FLAG_MAPPED));
  EXPECT_FALSE(hasMonotonicStamp(V4L2_BUF_FLAG_TIMESTAMP_COPY));
}

TEST(V4l2Stamp, AMonotonicStampLandsWhereTheFrameWasTakenOnASimulatedClock) {
  SimulatedClock clock;
  clock.set(1000.0);  // nowhere near CLOCK_MONOTONIC: only the offset can bring the stamp here
  const timeval taken = monotonicStampAgo(0.040);
  const BufferStamp stamp =
      bufferStamp(kMonotonic, taken, clock.now(), monotonicClockOffsetS(clock));
  EXPECT_EQ(stamp.source, TimestampSource::Driver);
  EXPECT_NEAR(stamp.rig_s, 1000.0 - 0.040, kClockReadingS);
  // The camera's latency beyond the stamp (uvcvideo stamps after exposure) comes on top.
  const CameraLatency latency(0.030);
  const ExposureEstimate exposure = latency.exposure(stamp.source, stamp.rig_s);
  EXPECT_NEAR(exposure.timestamp_s, 1000.0 - 0.070, kClockReadingS);
  EXPECT_DOUBLE_EQ(exposure.uncertainty_s, kKnownLatencyUncertaintyS);
  EXPECT_DOUBLE_EQ(CameraLatency().exposure(stamp.source, stamp.rig_s).uncertainty_s,
                   kUnknownDriverLatencyUncertaintyS);
}

TEST(V4l2Stamp, AMonotonicStampLandsWhereTheFrameWasTakenOnTheSteadyClock) {
  SteadyClock clock;
  const timeval taken = monotonicStampAgo(0.120);
  const double arrival = clock.now();
  const BufferStamp stamp = bufferStamp(kMonotonic, taken, arrival, monotonicClockOffsetS(clock));
  EXPECT_EQ(stamp.source, TimestampSource::Driver);
  EXPECT_NEAR(stamp.rig_s, arrival - 0.120, kClockReadingS);
}

TEST(V4l2Stamp, WithoutTheMonotonicFlagTheArrivalStands) {
  SimulatedClock clock;
  clock.set(50.0);
  const timeval taken = monotonicStampAgo(0.040);
  for (std::uint32_t flags : {std::uint32_t{V4L2_BUF_FLAG_TIMESTAMP_UNKNOWN},
                              std::uint32_t{V4L2_BUF_FLAG_TIMESTAMP_COPY}}) {
    const BufferStamp stamp = bufferStamp(flags, taken, clock.now(), monotonicClockOffsetS(clock));
    EXPECT_EQ(stamp.source, TimestampSource::Arrival) << flags;
    EXPECT_DOUBLE_EQ(stamp.rig_s, 50.0) << flags;
    // The latency is then the whole path from exposure to arrival.
    EXPECT_DOUBLE_EQ(CameraLatency(0.1).exposure(stamp.source, stamp.rig_s).timestamp_s, 49.9);
  }
  // The flag with no time in it says nothing either.
  const BufferStamp empty =
      bufferStamp(kMonotonic, timeval{0, 0}, clock.now(), monotonicClockOffsetS(clock));
  EXPECT_EQ(empty.source, TimestampSource::Arrival);
  EXPECT_DOUBLE_EQ(empty.rig_s, 50.0);
}

TEST(V4l2Stamp, AStampIsNeverAfterItsArrival) {
  SimulatedClock clock;
  clock.set(10.0);
  const timeval ahead = monotonicStampAgo(-0.5);  // half a second in the future
  const BufferStamp stamp =
      bufferStamp(kMonotonic, ahead, clock.now(), monotonicClockOffsetS(clock));
  EXPECT_EQ(stamp.source, TimestampSource::Driver);
  EXPECT_DOUBLE_EQ(stamp.rig_s, 10.0);
}

// Where a dequeued V4L2 buffer's stamp lands on the rig's clock. A driver that stamps on
// CLOCK_MONOTONIC (uvcvideo: at the start of the frame's transfer, after exposure) gives the
// best stamp there is, taken onto the rig's clock by the monotonic offset; a driver that
// stamps otherwise (V4L2_BUF_FLAG_TIMESTAMP_UNKNOWN, or COPY: an output's stamp passed on)
// gives nothing usable, and the arrival stands in. The camera's latency comes on top
// (CameraLatency). Pure: the caller reads the clocks.
#pragma once

#include <sys/time.h>

#include <cstdint>

#include "vergence/rig/camera_timing.hpp"

namespace vergence::rig {

// A timeval (seconds and microseconds) in seconds.
double timevalSeconds(const timeval& stamp);

// True when the buffer's flags say its stamp is on CLOCK_MONOTONIC.
bool hasMonotonicStamp(std::uint32_t buffer_flags);

struct BufferStamp {
  double rig_s = 0;  // never after the arrival
  TimestampSource source = TimestampSource::Arrival;
};

// The stamp of a buffer with `buffer_flags` and `stamp`, dequeued at `arrival_s` on the rig's
// clock, when CLOCK_MONOTONIC minus the rig's clock is `monotonic_offset_s`
// (monotonicClockOffsetS). A monotonic stamp of zero (a driver that set the flag and no time)
// counts as none. A stamp after the arrival can only be a clock read apart from ours by a
// few microseconds: it is the arrival.
BufferStamp bufferStamp(std::uint32_t buffer_flags, const timeval& stamp, double arrival_s,
                        double monotonic_offset_s);

}  // namespace vergence::rig

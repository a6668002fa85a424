// A V4L2 buffer's stamp onto the rig's clock, or the arrival when the driver's is not monotonic.
#include "vergence/rig/v4l2_stamp.hpp"

#include <linux/videodev2.h>

#include <algorithm>

namespace vergence::rig {

double timevalSeconds(const timeval& stamp) {
  return static_cast<double>(stamp.tv_sec) + 1e-6 * static_cast<double>(stamp.tv_usec);
}

bool hasMonotonicStamp(std::uint32_t buffer_flags) {
  return (buffer_flags & V4L2_BUF_FLAG_TIMESTAMP_MASK) == V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC;
}

BufferStamp bufferStamp(std::uint32_t buffer_flags, const timeval& stamp, double arrival_s,
                        double monotonic_offset_s) {
  if (!hasMonotonicStamp(buffer_flags) || (stamp.tv_sec == 0 && stamp.tv_usec == 0)) {
    return {arrival_s, TimestampSource::Arrival};
  }
  const double rig_s = timevalSeconds(stamp) - monotonic_offset_s;
  return {std::min(rig_s, arrival_s), TimestampSource::Driver};
}

}  // namespace vergence::rig

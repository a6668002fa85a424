// One V4L2 buffer's bytes -> a BGR image: MJPEG by TurboJPEG, YUYV (rows maybe padded to the
// driver's stride) by OpenCV. A frame cut short or corrupt is refused with the reason, so the
// reader counts and skips it instead of showing the loop half a face. One per reader thread
// (it owns a TurboJPEG handle).
#pragma once

#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>
#include <stdexcept>

#include "vergence/rig/jpeg_decoder.hpp"
#include "vergence/rig/jpeg_tables.hpp"
#include "vergence/rig/v4l2_format.hpp"

namespace vergence::rig {

class FrameDecodeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class V4l2FrameDecoder {
 public:
  // The image in `bytes_used` bytes at `data`, a frame of `format` (grantedFormatProblem has
  // passed it). Throws FrameDecodeError saying why not. The image owns its pixels: the buffer
  // can be queued again at once.
  cv::Mat decode(const GrantedFormat& format, const std::uint8_t* data, std::size_t bytes_used);

 private:
  JpegDecoder jpeg_;
};

}  // namespace vergence::rig

// MJPEG and YUYV buffers decoded to BGR, a short or corrupt one refused.
#include "vergence/rig/v4l2_frame_decoder.hpp"

#include <opencv2/imgproc.hpp>
#include <string>

namespace vergence::rig {

cv::Mat V4l2FrameDecoder::decode(const GrantedFormat& format, const std::uint8_t* data,
                                 std::size_t bytes_used) {
  if (data == nullptr || bytes_used == 0) throw FrameDecodeError("an empty buffer");
  if (isJpegFormat(format.pixel_format)) {
    try {
      return jpeg_.decode(data, bytes_used);
    } catch (const JpegDecodeError& e) {
      throw FrameDecodeError(e.what());
    }
  }
  if (format.pixel_format == kFourccYuyv) {
    if (format.width <= 0 || format.height <= 0 || format.bytes_per_line < 2 * format.width) {
      throw FrameDecodeError("YUYV of " + describeFormat(format) + " with rows of " +
                             std::to_string(format.bytes_per_line) + " bytes");
    }
    // The last row needs only its pixels, not the stride's padding after them.
    const std::size_t needed =
        static_cast<std::size_t>(format.bytes_per_line) * (format.height - 1) +
        static_cast<std::size_t>(2 * format.width);
    if (bytes_used < needed) {
      throw FrameDecodeError("a short YUYV frame (" + std::to_string(bytes_used) + " of " +
                             std::to_string(needed) + " bytes for " + describeFormat(format) + ")");
    }
    // OpenCV only reads through this header; cvtColor writes a new image of its own.
    const cv::Mat yuyv(format.height, format.width, CV_8UC2, const_cast<std::uint8_t*>(data),
                       static_cast<std::size_t>(format.bytes_per_line));
    cv::Mat bgr;
    cv::cvtColor(yuyv, bgr, cv::COLOR_YUV2BGR_YUYV);
    return bgr;
  }
  throw FrameDecodeError("no decoder for " + fourccName(format.pixel_format));
}

}  // namespace vergence::rig

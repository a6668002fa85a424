// JPEG bytes -> BGR image with TurboJPEG, for the sources that deliver JPEG (MJPEG webcams, IP
// cameras). One handle per decoder; not shared between threads (each reader owns one).
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include <opencv2/core.hpp>

namespace vergence::rig {

class JpegDecodeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class JpegDecoder {
 public:
  // Images larger than this on either side are refused before any pixel memory is taken.
  static constexpr int kMaxSide = 8192;

  JpegDecoder();
  ~JpegDecoder();
  JpegDecoder(const JpegDecoder&) = delete;
  JpegDecoder& operator=(const JpegDecoder&) = delete;

  // Throws JpegDecodeError saying why (not a JPEG, truncated, too large).
  cv::Mat decode(const std::uint8_t* data, std::size_t size);

 private:
  void* handle_;
};

}  // namespace vergence::rig

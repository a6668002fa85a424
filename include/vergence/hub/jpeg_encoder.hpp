// BGR image -> JPEG bytes with TurboJPEG. One handle per encoder; not shared between threads.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <opencv2/core.hpp>

namespace vergence::hub {

using JpegBytes = std::vector<std::uint8_t>;

class JpegEncoder {
 public:
  JpegEncoder();
  ~JpegEncoder();
  JpegEncoder(const JpegEncoder&) = delete;
  JpegEncoder& operator=(const JpegEncoder&) = delete;

  // `image` is 8-bit BGR (or grey); quality 1..100. Throws std::runtime_error on failure.
  JpegBytes encode(const cv::Mat& image, int quality);

  // An encoder for the calling thread, so callers on many threads never share a handle.
  static JpegEncoder& forThisThread();

 private:
  void* handle_;
};

}  // namespace vergence::hub

// TurboJPEG compression of the views the streams serve.
#include "vergence/hub/jpeg_encoder.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include <turbojpeg.h>

namespace vergence::hub {

JpegEncoder::JpegEncoder() : handle_(tjInitCompress()) {
  if (handle_ == nullptr) throw std::runtime_error("tjInitCompress failed");
}

JpegEncoder::~JpegEncoder() { tjDestroy(static_cast<tjhandle>(handle_)); }

JpegBytes JpegEncoder::encode(const cv::Mat& image, int quality) {
  if (image.empty() || image.depth() != CV_8U || (image.channels() != 3 && image.channels() != 1)) {
    throw std::runtime_error("jpeg: need a non-empty 8-bit BGR or grey image");
  }
  const cv::Mat contiguous = image.isContinuous() ? image : image.clone();
  const bool grey = contiguous.channels() == 1;
  unsigned char* buffer = nullptr;
  unsigned long size = 0;
  const int rc = tjCompress2(static_cast<tjhandle>(handle_), contiguous.data, contiguous.cols,
                             static_cast<int>(contiguous.step), contiguous.rows,
                             grey ? TJPF_GRAY : TJPF_BGR, &buffer, &size,
                             grey ? TJSAMP_GRAY : TJSAMP_420, std::clamp(quality, 1, 100),
                             TJFLAG_FASTDCT);
  if (rc != 0) {
    const std::string reason = tjGetErrorStr2(static_cast<tjhandle>(handle_));
    tjFree(buffer);
    throw std::runtime_error("jpeg: " + reason);
  }
  JpegBytes bytes(buffer, buffer + size);
  tjFree(buffer);
  return bytes;
}

JpegEncoder& JpegEncoder::forThisThread() {
  thread_local JpegEncoder encoder;
  return encoder;
}

}  // namespace vergence::hub

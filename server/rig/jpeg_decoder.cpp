// TurboJPEG decompression of the JPEG frames cameras deliver.
#include "vergence/rig/jpeg_decoder.hpp"

#include <limits>
#include <string>

#include <turbojpeg.h>

namespace vergence::rig {

JpegDecoder::JpegDecoder() : handle_(tjInitDecompress()) {
  if (handle_ == nullptr) throw std::runtime_error("tjInitDecompress failed");
}

JpegDecoder::~JpegDecoder() { tjDestroy(static_cast<tjhandle>(handle_)); }

cv::Mat JpegDecoder::decode(const std::uint8_t* data, std::size_t size) {
  if (size < 4 || data[0] != 0xFF || data[1] != 0xD8) {
    throw JpegDecodeError("not a JPEG (" + std::to_string(size) + " bytes without a JPEG start marker)");
  }
  if (size > std::numeric_limits<unsigned long>::max()) throw JpegDecodeError("JPEG too large");
  const auto handle = static_cast<tjhandle>(handle_);
  int width = 0, height = 0, subsampling = 0, colorspace = 0;
  if (tjDecompressHeader3(handle, data, static_cast<unsigned long>(size), &width, &height, &subsampling,
                          &colorspace) != 0) {
    throw JpegDecodeError(std::string("JPEG header: ") + tjGetErrorStr2(handle));
  }
  if (width <= 0 || height <= 0 || width > kMaxSide || height > kMaxSide) {
    throw JpegDecodeError("JPEG of " + std::to_string(width) + "x" + std::to_string(height) +
                          " is outside 1.." + std::to_string(kMaxSide) + " per side");
  }
  cv::Mat image(height, width, CV_8UC3);
  if (tjDecompress2(handle, data, static_cast<unsigned long>(size), image.data, width,
                    static_cast<int>(image.step), height, TJPF_BGR, TJFLAG_FASTDCT) != 0) {
    const std::string reason = tjGetErrorStr2(handle);
    // Webcams' MJPEG often draws harmless warnings (extraneous bytes before a marker); a
    // truncated frame (unplugged mid-transfer) is a warning too, but its lower part is grey:
    // refuse that one rather than show the loop half a face.
    const bool warning = tjGetErrorCode(handle) == TJERR_WARNING;
    if (!warning || reason.find("Premature end") != std::string::npos) {
      throw JpegDecodeError("JPEG data: " + reason);
    }
  }
  return image;
}

}  // namespace vergence::rig

// Reads a still image (PNG with libpng, JPEG with TurboJPEG) into an 8-bit BGR cv::Mat: the
// simulated face, a chessboard photo. Not OpenCV's imgcodecs, whose codecs pull GDAL, FFmpeg
// and about 170 more packages into the container image.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace vergence::rig {

class ImageFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The format is taken from the file's first bytes, not its name. Grey, palette, 16-bit and
// alpha images become 8-bit BGR (alpha composed onto black). Throws ImageFileError naming the
// file and the reason (missing, truncated, not PNG or JPEG).
cv::Mat readImageFile(const std::string& path);
// The same for bytes already in memory; `what` names them in errors.
cv::Mat decodeImage(const std::vector<std::uint8_t>& bytes, const std::string& what);

}  // namespace vergence::rig

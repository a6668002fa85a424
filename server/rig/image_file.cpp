// PNG and JPEG stills to BGR with libpng's simplified API and TurboJPEG.
#include "vergence/rig/image_file.hpp"

#include <png.h>
#include <turbojpeg.h>

#include <cstring>
#include <fstream>
#include <iterator>
#include <memory>

namespace vergence::rig {
namespace {

constexpr std::uint8_t kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

bool isPng(const std::vector<std::uint8_t>& b) {
  return b.size() >= 8 && std::memcmp(b.data(), kPngSignature, 8) == 0;
}
bool isJpeg(const std::vector<std::uint8_t>& b) {
  return b.size() >= 3 && b[0] == 0xFF && b[1] == 0xD8 && b[2] == 0xFF;
}

cv::Mat decodePng(const std::vector<std::uint8_t>& bytes, const std::string& what) {
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&image, bytes.data(), bytes.size())) {
    throw ImageFileError(what + ": not a readable PNG (" + image.message + ")");
  }
  image.format = PNG_FORMAT_BGR;
  cv::Mat bgr(static_cast<int>(image.height), static_cast<int>(image.width), CV_8UC3,
              cv::Scalar::all(0));
  if (!png_image_finish_read(&image, nullptr, bgr.data, static_cast<png_int_32>(bgr.step),
                             nullptr)) {
    const std::string reason = image.message;
    png_image_free(&image);
    throw ImageFileError(what + ": PNG decoding failed (" + reason + ")");
  }
  return bgr;
}

cv::Mat decodeJpeg(const std::vector<std::uint8_t>& bytes, const std::string& what) {
  std::unique_ptr<void, int (*)(tjhandle)> handle(tjInitDecompress(), tjDestroy);
  if (!handle) throw ImageFileError(what + ": tjInitDecompress failed");
  int width = 0, height = 0, subsampling = 0, colourspace = 0;
  if (tjDecompressHeader3(handle.get(), bytes.data(), bytes.size(), &width, &height, &subsampling,
                          &colourspace) != 0) {
    throw ImageFileError(what + ": not a readable JPEG (" + tjGetErrorStr2(handle.get()) + ")");
  }
  cv::Mat bgr(height, width, CV_8UC3);
  // A warning (a truncated file: "Premature end of JPEG file") is an error too: a still
  // image is read whole or not at all.
  if (tjDecompress2(handle.get(), bytes.data(), bytes.size(), bgr.data, width,
                    static_cast<int>(bgr.step), height, TJPF_BGR, TJFLAG_STOPONWARNING) != 0) {
    throw ImageFileError(what + ": JPEG decoding failed (" + tjGetErrorStr2(handle.get()) + ")");
  }
  return bgr;
}

}  // namespace

cv::Mat decodeImage(const std::vector<std::uint8_t>& bytes, const std::string& what) {
  if (isPng(bytes)) return decodePng(bytes, what);
  if (isJpeg(bytes)) return decodeJpeg(bytes, what);
  throw ImageFileError(what + ": neither PNG nor JPEG (" + std::to_string(bytes.size()) +
                       " bytes)");
}

cv::Mat readImageFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ImageFileError(path + ": cannot be read");
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                        std::istreambuf_iterator<char>());
  return decodeImage(bytes, path);
}

}  // namespace vergence::rig

// The V4L2 capability check, the pixel format preference and the driver's answers, as pure
// functions.
#include "vergence/rig/v4l2_format.hpp"

#include <linux/videodev2.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

namespace vergence::rig {

static_assert(kFourccMjpeg == V4L2_PIX_FMT_MJPEG);
static_assert(kFourccJpeg == V4L2_PIX_FMT_JPEG);
static_assert(kFourccYuyv == V4L2_PIX_FMT_YUYV);

std::string fourccName(std::uint32_t code) {
  std::string name;
  for (int shift = 0; shift < 32; shift += 8) {
    const auto c = static_cast<unsigned char>((code >> shift) & 0xFF);
    if (!std::isprint(c)) {
      char hex[16];
      std::snprintf(hex, sizeof hex, "0x%08x", code);
      return hex;
    }
    name += static_cast<char>(c);
  }
  // Some codes are padded with spaces ("Y16 "); the padding says nothing.
  while (!name.empty() && name.back() == ' ') name.pop_back();
  return name;
}

std::optional<std::string> captureCapabilityProblem(std::uint32_t capabilities,
                                                    std::uint32_t device_caps) {
  const std::uint32_t node =
      (capabilities & V4L2_CAP_DEVICE_CAPS) != 0 ? device_caps : capabilities;
  if ((node & V4L2_CAP_VIDEO_CAPTURE) == 0) {
    // A multi-planar capture node (some SoC cameras) is a capture device this reader cannot read.
    if ((node & V4L2_CAP_VIDEO_CAPTURE_MPLANE) != 0) {
      return "it captures multi-planar video, which this reader does not read";
    }
    return "it does not capture video (a metadata, output or radio node?)";
  }
  if ((node & V4L2_CAP_STREAMING) == 0)
    return "it captures video but has no streaming I/O (mmap buffers)";
  return std::nullopt;
}

bool isJpegFormat(std::uint32_t code) {
  return code == kFourccMjpeg || code == kFourccJpeg;
}

bool canDecodeFormat(std::uint32_t code) {
  return isJpegFormat(code) || code == kFourccYuyv;
}

std::vector<std::uint32_t> pixelFormatsToTry(const std::vector<std::uint32_t>& offered) {
  if (offered.empty()) return {kFourccMjpeg, kFourccYuyv};
  std::vector<std::uint32_t> order;
  for (std::uint32_t preferred : {kFourccMjpeg, kFourccJpeg, kFourccYuyv}) {
    if (std::find(offered.begin(), offered.end(), preferred) != offered.end())
      order.push_back(preferred);
  }
  return order;
}

std::optional<std::string> grantedFormatProblem(const GrantedFormat& granted) {
  if (!canDecodeFormat(granted.pixel_format)) {
    return "the driver gave " + fourccName(granted.pixel_format) + ", neither MJPEG nor YUYV";
  }
  if (granted.width <= 0 || granted.height <= 0) {
    return "the driver gave an empty size (" + std::to_string(granted.width) + "x" +
           std::to_string(granted.height) + ")";
  }
  if (granted.pixel_format == kFourccYuyv && granted.bytes_per_line < 2 * granted.width) {
    return "the driver gave YUYV rows of " + std::to_string(granted.bytes_per_line) +
           " bytes for a width of " + std::to_string(granted.width) + " (2 bytes a pixel)";
  }
  return std::nullopt;
}

std::string describeFormat(const GrantedFormat& granted) {
  return std::to_string(granted.width) + "x" + std::to_string(granted.height) + " " +
         fourccName(granted.pixel_format);
}

std::optional<FrameInterval> frameIntervalFor(double fps) {
  if (!std::isfinite(fps) || fps <= 0 || fps > 1e6) return std::nullopt;
  if (std::abs(fps - std::round(fps)) < 1e-6)
    return FrameInterval{1, static_cast<std::uint32_t>(std::round(fps))};
  return FrameInterval{1000, static_cast<std::uint32_t>(std::round(fps * 1000))};
}

std::optional<double> framesPerSecond(FrameInterval interval) {
  if (interval.numerator == 0 || interval.denominator == 0) return std::nullopt;
  return static_cast<double>(interval.denominator) / interval.numerator;
}

}  // namespace vergence::rig

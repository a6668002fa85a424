// What a V4L2 capture device is asked for and what its answers mean, without a device: whether
// a node can capture and stream, which pixel format to ask for among those it lists, whether
// the format the driver granted can be decoded, and the frame interval for a rate. Pure, so
// the choices are tested without a camera; V4L2Camera makes the ioctls.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace vergence::rig {

constexpr std::uint32_t fourcc(char a, char b, char c, char d) {
  return static_cast<std::uint32_t>(static_cast<unsigned char>(a)) |
         static_cast<std::uint32_t>(static_cast<unsigned char>(b)) << 8 |
         static_cast<std::uint32_t>(static_cast<unsigned char>(c)) << 16 |
         static_cast<std::uint32_t>(static_cast<unsigned char>(d)) << 24;
}
// The kernel's V4L2_PIX_FMT_MJPEG, _JPEG and _YUYV (checked against videodev2.h where used).
inline constexpr std::uint32_t kFourccMjpeg = fourcc('M', 'J', 'P', 'G');
inline constexpr std::uint32_t kFourccJpeg = fourcc('J', 'P', 'E', 'G');
inline constexpr std::uint32_t kFourccYuyv = fourcc('Y', 'U', 'Y', 'V');

// "MJPG", or the code in hex when its bytes are not printable.
std::string fourccName(std::uint32_t code);

// Why a node whose VIDIOC_QUERYCAP said `capabilities` and `device_caps` cannot be read as a
// camera (not a video capture device, or no streaming I/O), or nullopt when it can. The node's
// own device_caps count when the driver gives them (V4L2_CAP_DEVICE_CAPS): a UVC camera's
// metadata node shares the physical device's capabilities but captures no video.
std::optional<std::string> captureCapabilityProblem(std::uint32_t capabilities,
                                                    std::uint32_t device_caps);

bool isJpegFormat(std::uint32_t code);  // MJPEG, or JPEG as some drivers call the same
bool canDecodeFormat(std::uint32_t code);

// The pixel formats to ask VIDIOC_S_FMT for, best first, among those VIDIOC_ENUM_FMT listed.
// MJPEG first: most webcams deliver 30 fps at 640x480 and above only compressed over USB 2,
// and TurboJPEG decodes it in a few ms; YUYV (raw) next. An empty list (a driver that does not
// enumerate) gives both to try; a list with neither gives nothing (the device is refused).
std::vector<std::uint32_t> pixelFormatsToTry(const std::vector<std::uint32_t>& offered);

// The driver's answer to VIDIOC_S_FMT: the size and format it actually gives, whatever was asked.
struct GrantedFormat {
  std::uint32_t pixel_format = 0;
  int width = 0;
  int height = 0;
  int bytes_per_line = 0;        // a raw format's row stride (may be padded); 0 for JPEG
  std::uint32_t size_image = 0;  // the buffer size the driver needs for one frame
};

// Why frames in `granted` cannot be decoded (a format we have no decoder for, an empty size, a
// raw stride too short for its width), or nullopt when they can.
std::optional<std::string> grantedFormatProblem(const GrantedFormat& granted);

// "640x480 MJPG"
std::string describeFormat(const GrantedFormat& granted);

// The VIDIOC_S_PARM time per frame for `fps`: 1/fps exactly for a whole rate (what UVC
// cameras list), else to a thousandth of a frame per second. nullopt for a rate that is not
// positive and finite (the driver's own rate is kept).
struct FrameInterval {
  std::uint32_t numerator = 1;
  std::uint32_t denominator = 30;
};
std::optional<FrameInterval> frameIntervalFor(double fps);
// The rate a granted interval means; nullopt for a zero interval (a driver that did not say).
std::optional<double> framesPerSecond(FrameInterval interval);

}  // namespace vergence::rig

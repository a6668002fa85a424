// MJPEG part framing as ffmpeg, OpenCV, browsers and VLC read it.
#include "vergence/api/mjpeg.hpp"

#include <cstdio>

namespace vergence::api::mjpeg {

std::string contentType() { return std::string("multipart/x-mixed-replace;boundary=") + kBoundary; }

void appendPart(std::string& out, const std::vector<std::uint8_t>& jpeg, double timestamp_s) {
  char header[192];
  const int n = std::snprintf(header, sizeof header,
                              "--%s\r\nContent-Type: image/jpeg\r\nContent-Length: %zu\r\nX-Timestamp: %.6f\r\n\r\n",
                              kBoundary, jpeg.size(), timestamp_s);
  out.append(header, static_cast<std::size_t>(n));
  out.append(reinterpret_cast<const char*>(jpeg.data()), jpeg.size());
  out.append("\r\n");
}

}  // namespace vergence::api::mjpeg

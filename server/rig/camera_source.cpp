// Which reader a real camera source gets.
#include "vergence/rig/camera_source.hpp"

#include <algorithm>
#include <cctype>

#include "vergence/rig/mjpeg_http_camera.hpp"
#include "vergence/rig/v4l2_camera.hpp"
#include "vergence/rig/videoio_support.hpp"

namespace vergence::rig {

SourceKind classifySource(const std::string& source) {
  if (!source.empty() && std::all_of(source.begin(), source.end(), [](unsigned char c) { return std::isdigit(c); })) {
    return SourceKind::DeviceIndex;
  }
  if (source.rfind("/dev/", 0) == 0) return SourceKind::DevicePath;
  if (source.find("://") != std::string::npos) return SourceKind::Url;
  return SourceKind::File;
}

CameraReader cameraReaderFor(const std::string& source) {
  // A device is read through V4L2 itself to keep the driver's buffer stamps, which OpenCV's
  // reader hides. http:// MJPEG is read part by part to keep each part's X-Timestamp; OpenCV's
  // FFmpeg reader would hide it and buffer frames. The rest (rtsp, https, files) is OpenCV's.
  const SourceKind kind = classifySource(source);
  if (kind == SourceKind::DeviceIndex || kind == SourceKind::DevicePath) return CameraReader::V4L2;
  if (parseHttpUrl(source)) return CameraReader::MjpegHttp;
  return CameraReader::OpenCvVideoio;
}

std::unique_ptr<CameraSource> makeCameraSource(const CameraRequest& request, const Clock& clock,
                                               BackoffPolicy backoff) {
  switch (cameraReaderFor(request.source)) {
    case CameraReader::V4L2:
      return std::make_unique<V4L2Camera>(request, clock, backoff);
    case CameraReader::MjpegHttp:
      return std::make_unique<MjpegHttpCamera>(request, clock, backoff);
    case CameraReader::OpenCvVideoio:
      break;
  }
  return makeVideoioCamera(request, clock, backoff);
}

}  // namespace vergence::rig

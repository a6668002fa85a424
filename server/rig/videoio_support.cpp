// Which camera sources a build without videoio refuses, and how it says so.
#include "vergence/rig/videoio_support.hpp"

#include "vergence/config/config.hpp"

namespace vergence::rig {

std::optional<std::string> videoioRefusal(const std::string& key, const std::string& source,
                                          bool videoio_built) {
  if (videoio_built || source == "sim" || replayFolder(source)) return std::nullopt;
  if (cameraReaderFor(source) != CameraReader::OpenCvVideoio) return std::nullopt;
  return key + ": \"" + source +
         "\" is read through OpenCV's videoio (rtsp://, https:// and video files), and this "
         "build has no videoio (built with VERGENCE_WITH_VIDEOIO=OFF, as the lean container "
         "image is); use a V4L2 device (\"/dev/video0\"), an http:// MJPEG URL, or a build "
         "with videoio (the vergence:videoio image)";
}

}  // namespace vergence::rig

// One camera of the pair as the stereo pairing sees it: a reader on its own thread that keeps
// only the newest frame, reports its state and is told the camera's latency. V4L2 devices are
// read directly, the driver's stamps kept; MJPEG over http:// part by part, its stamps kept;
// OpenCV's videoio reads rtsp://, https:// and files (a build may leave it out,
// rig/videoio_support.hpp).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "vergence/rig/clock.hpp"
#include "vergence/rig/stereo_camera.hpp"

namespace vergence::rig {

struct CameraRequest {
  std::string source;
  int width = 640;
  int height = 480;
  double fps = 30;
  std::optional<double> latency_s;  // configured; nullopt: unknown
};

// What a source string names: "0" a device index, "/dev/..." a device path, "scheme://..." a
// URL, anything else a file.
enum class SourceKind { DeviceIndex, DevicePath, Url, File };
SourceKind classifySource(const std::string& source);

// Which reader a real source gets: devices V4L2Camera, http:// URLs MjpegHttpCamera, everything
// else (rtsp://, https://, video files) OpenCvCamera through OpenCV's videoio.
enum class CameraReader { V4L2, MjpegHttp, OpenCvVideoio };
CameraReader cameraReaderFor(const std::string& source);

struct BackoffPolicy {
  double initial_s = 0.25;
  double max_s = 5.0;
};

class CameraSource {
 public:
  virtual ~CameraSource() = default;
  // The newest frame with a sequence above `after`, waiting up to `timeout_s` for one.
  virtual std::optional<Frame> newerThan(std::uint64_t after, double timeout_s) = 0;
  virtual CameraState state() const = 0;
  // The camera's latency beyond its frames' own stamps (see StereoCamera::setLatencyS).
  virtual void setLatencyS(std::optional<double> latency_s) = 0;
};

// The reader cameraReaderFor(request.source) names. In a build without videoio an OpenCV source
// throws std::runtime_error (checkSources has refused such a configuration at start already).
std::unique_ptr<CameraSource> makeCameraSource(const CameraRequest& request, const Clock& clock,
                                               BackoffPolicy backoff = {});

}  // namespace vergence::rig

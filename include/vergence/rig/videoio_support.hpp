// Whether this build has OpenCV's videoio (CMake option VERGENCE_WITH_VIDEOIO), and what that
// means for a configured camera. The lean container image leaves videoio out: with it go
// FFmpeg, GStreamer and ~178 Debian packages, needed only for rtsp://, https:// and video-file
// cameras; V4L2 devices and http:// MJPEG have readers of their own. The decision is a pure
// function of the source and the flag, so the normal build tests both answers.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "vergence/rig/camera_source.hpp"

namespace vergence::rig {

// True when this build reads cameras through OpenCV's videoio.
bool videoioBuilt();

// Why the camera configured as `key` ("cameras.left") with `source` cannot be read by a build
// with (`videoio_built`) or without videoio; nullopt when it can. "sim" and "replay:DIR" need
// no camera reader at all.
std::optional<std::string> videoioRefusal(const std::string& key, const std::string& source,
                                          bool videoio_built);

// OpenCvCamera for `request`; in a build without videoio, throws std::runtime_error saying so.
std::unique_ptr<CameraSource> makeVideoioCamera(const CameraRequest& request, const Clock& clock,
                                                BackoffPolicy backoff);

}  // namespace vergence::rig

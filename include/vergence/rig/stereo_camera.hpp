// The camera pair as the loop sees it: real (OpenCV V4L2, URL, file) or simulated, the same way.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

namespace vergence::rig {

struct Frame {
  cv::Mat image;            // BGR, 8 bit; never written after it is published
  double timestamp_s = 0;   // capture (exposure) time on the rig's clock
  std::uint64_t sequence = 0;
};

struct StereoFrame {
  Frame left, right;
  double skewS() const { return right.timestamp_s - left.timestamp_s; }
};

struct CameraState {
  std::string source;       // as configured: "sim", "/dev/video0", a URL, a file
  bool ok = false;
  std::string error;        // why not, when not ok
  double fps = 0;           // measured delivery rate
  std::uint64_t frames = 0;
  std::uint64_t dropped = 0;  // frames overwritten before anyone took them
  int reopen_attempts = 0;
};

struct StereoCameraStatus {
  CameraState left, right;
  double last_skew_s = 0;
  bool simulated = false;
};

class StereoCamera {
 public:
  virtual ~StereoCamera() = default;
  // The next pair newer than the last one returned; nullopt after `timeout_s` without one
  // (a source is down) so the caller can keep running.
  virtual std::optional<StereoFrame> next(double timeout_s) = 0;
  virtual StereoCameraStatus status() const = 0;
  virtual int width() const = 0;
  virtual int height() const = 0;
};

}  // namespace vergence::rig

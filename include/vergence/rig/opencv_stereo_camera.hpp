// Two real cameras (OpenCV or MJPEG over HTTP, see makeCameraSource) as one stereo pair: a pair
// is handed out once both eyes have a frame newer than the last pair, and the skew between their
// capture times is reported.
#pragma once

#include <memory>

#include "vergence/config/config.hpp"
#include "vergence/rig/camera_source.hpp"
#include "vergence/rig/stereo_camera.hpp"

namespace vergence::rig {

class OpenCvStereoCamera final : public StereoCamera {
 public:
  OpenCvStereoCamera(const CamerasConfig& config, const Clock& clock, BackoffPolicy backoff = {});

  std::optional<StereoFrame> next(double timeout_s) override;
  StereoCameraStatus status() const override;
  int width() const override { return width_; }
  int height() const override { return height_; }
  void setLatencyS(int eye, std::optional<double> latency_s) override;

 private:
  const Clock& clock_;
  int width_, height_;
  std::unique_ptr<CameraSource> left_, right_;
  std::uint64_t last_left_ = 0, last_right_ = 0;
  mutable std::mutex mutex_;
  double last_skew_s_ = 0;
};

}  // namespace vergence::rig

// Two real cameras paired by arrival.
#include "vergence/rig/opencv_stereo_camera.hpp"

#include <cmath>

namespace vergence::rig {

OpenCvStereoCamera::OpenCvStereoCamera(const CamerasConfig& config, const Clock& clock, BackoffPolicy backoff)
    : clock_(clock), width_(config.width), height_(config.height) {
  left_ = makeCameraSource(
      CameraRequest{config.left, config.width, config.height, config.fps, configuredLatencyS(config, 0)}, clock, backoff);
  right_ = makeCameraSource(
      CameraRequest{config.right, config.width, config.height, config.fps, configuredLatencyS(config, 1)}, clock, backoff);
}

std::optional<StereoFrame> OpenCvStereoCamera::next(double timeout_s) {
  const double deadline = clock_.now() + timeout_s;
  // Both eyes wait on their own reader; whichever arrives second completes the pair.
  auto left = left_->newerThan(last_left_, timeout_s);
  if (!left) return std::nullopt;
  auto right = right_->newerThan(last_right_, std::max(0.0, deadline - clock_.now()));
  if (!right) return std::nullopt;
  last_left_ = left->sequence;
  last_right_ = right->sequence;
  StereoFrame pair{std::move(*left), std::move(*right)};
  std::lock_guard lock(mutex_);
  last_skew_s_ = pair.skewS();
  return pair;
}

void OpenCvStereoCamera::setLatencyS(int eye, std::optional<double> latency_s) {
  checkEye(eye);
  (eye == 0 ? left_ : right_)->setLatencyS(latency_s);
}

StereoCameraStatus OpenCvStereoCamera::status() const {
  StereoCameraStatus status;
  status.left = left_->state();
  status.right = right_->state();
  std::lock_guard lock(mutex_);
  status.last_skew_s = last_skew_s_;
  return status;
}

}  // namespace vergence::rig

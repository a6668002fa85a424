// One real camera through OpenCV: a stream URL (rtsp://, https://) or a video file (looped);
// a V4L2 device too when asked directly (makeCameraSource gives devices to V4L2Camera). Read on its own thread that keeps only the newest
// frame, so a slow consumer never builds up latency; a source that fails is reported and
// reopened with backoff.
#pragma once

#include <condition_variable>
#include <mutex>
#include <optional>
#include <stop_token>
#include <string>
#include <thread>

#include <opencv2/videoio.hpp>

#include "vergence/rig/arrival_meter.hpp"
#include "vergence/rig/camera_source.hpp"
#include "vergence/rig/clock.hpp"
#include "vergence/rig/stereo_camera.hpp"
#include "vergence/rig/thread_guard.hpp"

namespace vergence::rig {

class OpenCvCamera final : public CameraSource {
 public:
  OpenCvCamera(CameraRequest request, const Clock& clock, BackoffPolicy backoff = {});
  ~OpenCvCamera() override;
  OpenCvCamera(const OpenCvCamera&) = delete;
  OpenCvCamera& operator=(const OpenCvCamera&) = delete;

  // The newest frame with a sequence above `after`, waiting up to `timeout_s` for one.
  std::optional<Frame> newerThan(std::uint64_t after, double timeout_s) override;
  CameraState state() const override;
  // Exposure-to-arrival delay (OpenCV gives no exposure stamp); nullopt: the configured one.
  void setLatencyS(std::optional<double> latency_s) override { latency_.set(latency_s); }

 private:
  void run(std::stop_token stop);
  void read(std::stop_token stop);
  bool open();
  void failed(const std::string& why);
  void publish(cv::Mat image, double arrival_s);

  CameraRequest request_;
  SourceKind kind_;
  const Clock& clock_;
  BackoffPolicy backoff_;
  CameraLatency latency_;
  cv::VideoCapture capture_;  // only the reader thread touches it

  mutable std::mutex mutex_;
  std::condition_variable_any arrived_;
  std::optional<Frame> newest_;
  std::uint64_t taken_ = 0;  // highest sequence handed out, to count dropped frames
  CameraState state_;
  ArrivalMeter arrivals_;  // ok, frames and fps of state_
  FailureLog failures_;
  std::jthread thread_;  // last: it uses everything above
};

}  // namespace vergence::rig

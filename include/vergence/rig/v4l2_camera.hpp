// One V4L2 capture device read directly, as ustreamer and mjpg-streamer do: the format asked
// for (MJPEG preferred, YUYV else) and what the driver granted reported, four mmap buffers,
// poll() with a timeout so a stop is never blocked on a silent camera. Each frame carries the
// driver's buffer stamp when it is on CLOCK_MONOTONIC (the camera's latency beyond it applied),
// else its arrival. Newest frame wins; a node that is not a camera is refused by name; a device
// that vanishes (unplugged: ENODEV, EIO) is reported and reopened with backoff.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <stop_token>
#include <string>
#include <thread>
#include <vector>

#include "vergence/rig/arrival_meter.hpp"
#include "vergence/rig/camera_source.hpp"
#include "vergence/rig/camera_timing.hpp"
#include "vergence/rig/clock.hpp"
#include "vergence/rig/thread_guard.hpp"
#include "vergence/rig/v4l2_format.hpp"
#include "vergence/rig/v4l2_frame_decoder.hpp"
#include "vergence/rig/v4l2_stamp.hpp"

struct v4l2_buffer;  // <linux/videodev2.h>, kept out of this header

namespace vergence::rig {

// The node a device source names: "2" is /dev/video2, a path is itself.
std::string v4l2DevicePath(const std::string& source);

class V4l2Device;  // the open node and its mapped buffers (v4l2_camera.cpp)

class V4L2Camera final : public CameraSource {
 public:
  // A camera that delivers nothing this long is taken for gone and reopened (the MJPEG reader's
  // read timeout, likewise): a few frames at its rate, at least this.
  static constexpr double kMinSilenceS = 2.0;

  V4L2Camera(CameraRequest request, const Clock& clock, BackoffPolicy backoff = {});
  ~V4L2Camera() override;
  V4L2Camera(const V4L2Camera&) = delete;
  V4L2Camera& operator=(const V4L2Camera&) = delete;

  std::optional<Frame> newerThan(std::uint64_t after, double timeout_s) override;
  CameraState state() const override;
  void setLatencyS(std::optional<double> latency_s) override { latency_.set(latency_s); }

 private:
  void run(std::stop_token stop);
  void capture(std::stop_token stop);
  // Opens and starts the device; on failure reports why and returns false.
  bool open();
  // Waits for the driver's newest filled buffer, decodes it and queues it again; false (the
  // reason in the state) when the device must be reopened. Likewise the steps below.
  bool readNewest();
  bool dequeueNewest(std::optional<v4l2_buffer>& newest);
  bool decodeAndRequeue(v4l2_buffer& filled);
  bool requeue(v4l2_buffer& buffer);
  void publish(cv::Mat image, double arrival_s, BufferStamp stamp,
               std::shared_ptr<const std::vector<std::uint8_t>> jpeg);
  void countDropped(std::uint64_t frames);
  void skipped(const std::string& why);
  void failed(const std::string& why);
  void waitBeforeReopening(const std::stop_token& stop);

  CameraRequest request_;
  std::string path_;
  const Clock& clock_;
  BackoffPolicy backoff_;
  CameraLatency latency_;
  V4l2FrameDecoder decoder_;            // the reader thread's only
  std::unique_ptr<V4l2Device> device_;  // likewise
  double last_frame_at_ = 0;            // rig clock, for the silence limit
  double next_backoff_s_ = 0;           // grows with each failed attempt, reset by a frame

  mutable std::mutex mutex_;
  std::condition_variable_any arrived_;
  std::optional<Frame> newest_;
  std::uint64_t taken_ = 0;  // highest sequence handed out, to count dropped frames
  CameraState state_;
  std::string format_detail_;  // what the driver granted, for the state's timestamp detail
  ArrivalMeter arrivals_;  // ok, frames and fps of state_
  FailureLog failures_;
  std::jthread thread_;  // last: it uses everything above
};

}  // namespace vergence::rig

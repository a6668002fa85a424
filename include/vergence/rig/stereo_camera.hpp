// The camera pair as the loop sees it: real (OpenCV V4L2, URL, file) or simulated, the same way.
// Each frame says when it was exposed, how sure that is, and where the stamp came from.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "vergence/rig/camera_timing.hpp"

namespace vergence::rig {

struct Frame {
  cv::Mat image;            // BGR, 8 bit; never written after it is published
  // Best estimate of the exposure time on the rig's clock: the source's own stamp (or the
  // arrival when it gives none) minus the camera's latency beyond that stamp.
  double timestamp_s = 0;
  std::uint64_t sequence = 0;
  double arrival_s = 0;     // when the frame reached us, rig clock
  TimestampSource timestamp_source = TimestampSource::Arrival;
  // How far `timestamp_s` may be from the real exposure: small for an exact or driver stamp
  // with a known latency, large when the latency is unknown.
  double timing_uncertainty_s = 0;
  // The source's own JPEG bytes of `image` when it gave JPEG (MJPEG cameras, a replayed
  // recording), so streams and recordings pass them on without encoding again; else null.
  std::shared_ptr<const std::vector<std::uint8_t>> encoded;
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
  // Timing: where the newest frame's stamp came from, the latency applied beyond it and
  // where that latency comes from, and the newest frame's timing uncertainty.
  TimestampSource timestamp_source = TimestampSource::Arrival;
  std::string timestamp_detail;  // e.g. "X-Timestamp on our wall clock", "offset learnt from arrivals"
  std::optional<double> latency_s;  // nullopt: unknown
  LatencyOrigin latency_origin = LatencyOrigin::Unknown;
  double timing_uncertainty_s = 0;
  std::uint64_t thread_failures = 0;  // exceptions caught at the top of its reader thread
  std::string last_failure;           // the newest of them, with the thread's name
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
  // Sets one camera's latency at run time (eye 0 left, 1 right): the delay between exposure
  // and the source's own stamp, or for a source without stamps between exposure and arrival.
  // Frames stamped from then on use it. nullopt forgets it: the configured latency applies
  // again (cameras.latency_ms), or none. Any thread may call it.
  virtual void setLatencyS(int eye, std::optional<double> latency_s) = 0;
};

}  // namespace vergence::rig

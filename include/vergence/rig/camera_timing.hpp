// When a frame was exposed: where its stamp comes from, the camera's latency beyond that stamp
// (configured, or measured and set at run time) and how sure the resulting estimate is.
#pragma once

#include <mutex>
#include <optional>
#include <string>

#include "vergence/config/config.hpp"

namespace vergence::rig {

enum class TimestampSource {
  Simulated,   // the simulator's exact exposure time
  Driver,      // the kernel driver's buffer stamp (V4L2, CLOCK_MONOTONIC)
  PartHeader,  // an MJPEG part's X-Timestamp (mjpg-streamer's wall-clock seconds)
  Arrival,     // none given: when the frame reached us
};
const char* timestampSourceName(TimestampSource source);  // simulated | driver | part_header | arrival

enum class LatencyOrigin { Unknown, Configured, Measured };
const char* latencyOriginName(LatencyOrigin origin);  // unknown | configured | measured

struct ExposureEstimate {
  double timestamp_s = 0;
  double uncertainty_s = 0;
};

// How sure an estimate is. A known latency leaves the jitter of the path; an unknown one
// leaves what such a source typically hides: nothing for the simulator's exact stamp, about a
// frame and its encoding for a driver stamp taken at transfer, the whole path for arrivals.
// A stamp is never before the exposure, so these are the largest latency a frame may hide
// (the window either side of the stamp: its late half costs nothing, no command comes before
// the frame is seen). A part header is an IP camera's own stamp, which mjpg-streamer takes when
// it grabs the frame, after the webcam's own 50-150 ms: at 0.1 s a head 150 ms late behind its
// stamps was measured still while moving, and its tilt hunted 50 qus to and fro for 25 s.
inline constexpr double kKnownLatencyUncertaintyS = 0.005;
inline constexpr double kUnknownDriverLatencyUncertaintyS = 0.12;
inline constexpr double kUnknownPartHeaderLatencyUncertaintyS = 0.3;
inline constexpr double kUnknownArrivalLatencyUncertaintyS = 0.35;

// How much latency a source's stamp may hide when nobody knows it (the constants above).
double unknownLatencyUncertaintyS(TimestampSource source);

// cameras.latency_ms for one eye (0 left, 1 right), in seconds.
std::optional<double> configuredLatencyS(const CamerasConfig& cameras, int eye);
// Throws std::out_of_range unless eye is 0 (left) or 1 (right).
void checkEye(int eye);

// One camera's latency: the configured value, overridden at run time. Thread-safe: the reader
// thread stamps frames while the API or calibration sets it.
class CameraLatency {
 public:
  explicit CameraLatency(std::optional<double> configured_s = std::nullopt);

  // nullopt: back to the configured value. Throws std::invalid_argument for a negative or
  // non-finite latency.
  void set(std::optional<double> latency_s);
  std::optional<double> latencyS() const;
  LatencyOrigin origin() const;

  // The exposure of a frame the source stamped `stamp_s` (rig clock; the arrival for an
  // Arrival source) to within `stamp_uncertainty_s`.
  ExposureEstimate exposure(TimestampSource source, double stamp_s,
                            double stamp_uncertainty_s = 0) const;

 private:
  std::optional<double> configured_s_;
  mutable std::mutex mutex_;
  std::optional<double> measured_s_;
};

}  // namespace vergence::rig

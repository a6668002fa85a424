// Exposure estimates from a source's stamp and the camera's latency.
#include "vergence/rig/camera_timing.hpp"

#include <cmath>
#include <stdexcept>

namespace vergence::rig {

const char* timestampSourceName(TimestampSource source) {
  switch (source) {
    case TimestampSource::Simulated: return "simulated";
    case TimestampSource::Driver: return "driver";
    case TimestampSource::PartHeader: return "part_header";
    case TimestampSource::Arrival: return "arrival";
  }
  return "?";
}

const char* latencyOriginName(LatencyOrigin origin) {
  switch (origin) {
    case LatencyOrigin::Unknown: return "unknown";
    case LatencyOrigin::Configured: return "configured";
    case LatencyOrigin::Measured: return "measured";
  }
  return "?";
}

std::optional<double> configuredLatencyS(const CamerasConfig& cameras, int eye) {
  checkEye(eye);
  const std::optional<double>& ms = eye == 0 ? cameras.left_latency_ms : cameras.right_latency_ms;
  if (!ms) return std::nullopt;
  return *ms / 1000.0;
}

void checkEye(int eye) {
  if (eye != 0 && eye != 1) throw std::out_of_range("camera eye " + std::to_string(eye) + " is neither 0 (left) nor 1 (right)");
}

namespace {
void check(std::optional<double> latency_s, const char* what) {
  if (latency_s && (!std::isfinite(*latency_s) || *latency_s < 0)) {
    throw std::invalid_argument(std::string(what) + ": a latency must be finite and not negative, got " +
                                std::to_string(*latency_s));
  }
}

}  // namespace

double unknownLatencyUncertaintyS(TimestampSource source) {
  switch (source) {
    case TimestampSource::Simulated: return 0;
    case TimestampSource::Driver: return kUnknownDriverLatencyUncertaintyS;
    case TimestampSource::PartHeader: return kUnknownPartHeaderLatencyUncertaintyS;
    case TimestampSource::Arrival: return kUnknownArrivalLatencyUncertaintyS;
  }
  return kUnknownArrivalLatencyUncertaintyS;
}

CameraLatency::CameraLatency(std::optional<double> configured_s) : configured_s_(configured_s) {
  check(configured_s, "configured latency");
}

void CameraLatency::set(std::optional<double> latency_s) {
  check(latency_s, "latency");
  std::lock_guard lock(mutex_);
  measured_s_ = latency_s;
}

std::optional<double> CameraLatency::latencyS() const {
  std::lock_guard lock(mutex_);
  return measured_s_ ? measured_s_ : configured_s_;
}

LatencyOrigin CameraLatency::origin() const {
  std::lock_guard lock(mutex_);
  if (measured_s_) return LatencyOrigin::Measured;
  return configured_s_ ? LatencyOrigin::Configured : LatencyOrigin::Unknown;
}

ExposureEstimate CameraLatency::exposure(TimestampSource source, double stamp_s,
                                         double stamp_uncertainty_s) const {
  const std::optional<double> latency = latencyS();
  if (latency) return {stamp_s - *latency, stamp_uncertainty_s + kKnownLatencyUncertaintyS};
  // Unknown: the stamp is the best single guess, and the uncertainty says how poor it is.
  return {stamp_s, stamp_uncertainty_s + unknownLatencyUncertaintyS(source)};
}

}  // namespace vergence::rig

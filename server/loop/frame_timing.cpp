// A frame's exposure against the modelled moves of the head.
#include "vergence/loop/frame_timing.hpp"

#include <algorithm>
#include <cmath>

namespace vergence::loop {

ExposureWindow exposureOf(double left_s, double left_uncertainty_s, double right_s,
                          double right_uncertainty_s) {
  ExposureWindow w;
  w.exposure_s = 0.5 * (left_s + right_s);
  w.uncertainty_s =
      0.5 * std::abs(left_s - right_s) + std::max(left_uncertainty_s, right_uncertainty_s);
  return w;
}

FrameMotion frameMotion(const control::SettleModel& settle, const ExposureWindow& exposure,
                        double jitter_s) {
  FrameMotion m;
  m.exposure_s = exposure.exposure_s;
  m.uncertainty_s = std::max(0.0, exposure.uncertainty_s);
  const double from = m.exposure_s - m.uncertainty_s;
  const double to = m.exposure_s + m.uncertainty_s;
  m.at_rest = settle.restingOver(from, to);
  const double jitter = jitter_s;
  for (Joint joint : kAllJoints) {
    const int i = static_cast<int>(joint);
    m.position_qus[i] = settle.positionAt(joint, m.exposure_s);
    m.speed_qus_s[i] = settle.speedAt(joint, m.exposure_s);
    // Half the travel over the window, as a spread either side of the estimate.
    m.sigma_qus[i] = m.at_rest ? 0.0 : 0.5 * settle.spreadQus(joint, from - jitter, to + jitter);
    // The slower horn lags most at the window's start (the earliest it may have been exposed).
    m.model_error_qus[i] =
        m.at_rest ? 0.0
                  : std::max(settle.lagQus(joint, from, kSlowestServoFactor),
                             settle.lagQus(joint, m.exposure_s, kSlowestServoFactor));
  }
  return m;
}

ExposurePose exposurePose(const control::ControlContext& context, const FrameMotion& motion) {
  ExposurePose pose;
  pose.moving = !motion.at_rest;
  std::array<double, 4> angle{};
  for (Joint joint : kAllJoints) {
    const int i = static_cast<int>(joint);
    angle[i] = context.angleOf(joint, motion.position_qus[i]);
    if (!pose.moving) continue;
    // Half a quantum: the Maestro's pulses are whole quarter-microseconds.
    const double sigma_qus = motion.sigma_qus[i] + motion.model_error_qus[i] + 0.5;
    pose.sigma_deg[i] = sigma_qus / context.qusPerDegree(joint);
  }
  pose.angles.pan_deg = angle[static_cast<int>(Joint::Pan)];
  pose.angles.tilt_deg = angle[static_cast<int>(Joint::Tilt)];
  pose.angles.left_deg = angle[static_cast<int>(Joint::Left)];
  pose.angles.right_deg = angle[static_cast<int>(Joint::Right)];
  return pose;
}

}  // namespace vergence::loop

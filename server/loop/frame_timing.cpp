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

FrameMotion frameMotion(const control::SettleModel& settle, const ExposureWindow& exposure) {
  FrameMotion m;
  m.exposure_s = exposure.exposure_s;
  m.uncertainty_s = std::max(0.0, exposure.uncertainty_s);
  const double from = m.exposure_s - m.uncertainty_s;
  const double to = m.exposure_s + m.uncertainty_s;
  m.at_rest = settle.restingOver(from, to);
  const double jitter = control::SettleModel::kTimingJitterS;
  for (Joint joint : kAllJoints) {
    const int i = static_cast<int>(joint);
    m.position_qus[i] = settle.positionAt(joint, m.exposure_s);
    m.speed_qus_s[i] = settle.speedAt(joint, m.exposure_s);
    // Half the travel over the window, as a spread either side of the estimate.
    m.sigma_qus[i] = m.at_rest ? 0.0 : 0.5 * settle.spreadQus(joint, from - jitter, to + jitter);
  }
  return m;
}

}  // namespace vergence::loop

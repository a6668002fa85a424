// The servo motion model that decides which frames show the head at rest.
#include "vergence/control/settle_model.hpp"

#include <algorithm>
#include <cmath>

namespace vergence::control {

namespace {
constexpr double kMaestroUpdateS = 0.010;  // the Maestro changes its pulses every 10 ms
}

SettleModel::SettleModel(const ServosConfig& servos, double margin_s)
    : servos_(servos), margin_s_(margin_s) {}

void SettleModel::reset(const rig::JointPositions& positions, double time_s) {
  for (int i = 0; i < 4; ++i) moves_[i] = {double(positions[i]), double(positions[i]), time_s, 0};
  arrival_s_ = time_s;
}

double SettleModel::travelTimeS(const JointConfig& joint, double distance_qus) {
  const double distance_deg = std::abs(distance_qus) / joint.qus_per_degree;
  if (distance_deg <= 0) return 0;
  // The pulse: jumps, or ramps at the Maestro's speed, with its acceleration both ways.
  double pulse_s = 0;
  const double v = joint.speed_deg_s, a = joint.accel_deg_s2;
  if (a > 0 && v > 0) {
    pulse_s = distance_deg < v * v / a ? 2 * std::sqrt(distance_deg / a) : distance_deg / v + v / a;
  } else if (a > 0) {
    pulse_s = 2 * std::sqrt(distance_deg / a);
  } else if (v > 0) {
    pulse_s = distance_deg / v;
  }
  // The horn follows the pulse no faster than its own slew rate.
  const double horn_s = joint.servo_speed_deg_s > 0 ? distance_deg / joint.servo_speed_deg_s : 0;
  return std::max(pulse_s, horn_s) + kMaestroUpdateS;
}

double SettleModel::positionAt(Joint joint, double time_s) const {
  const Move& m = moves_[static_cast<int>(joint)];
  if (m.duration_s <= 0 || time_s >= m.start_s + m.duration_s) return m.to;
  const double f = std::clamp((time_s - m.start_s) / m.duration_s, 0.0, 1.0);
  return m.from + (m.to - m.from) * f;
}

void SettleModel::commanded(const rig::JointPositions& targets, double time_s) {
  for (Joint joint : kAllJoints) {
    const int i = static_cast<int>(joint);
    if (std::abs(targets[i] - moves_[i].to) < 0.5) continue;
    const double from = positionAt(joint, time_s);
    const double duration = travelTimeS(servos_.joint(joint), targets[i] - from);
    moves_[i] = {from, double(targets[i]), time_s, duration};
    arrival_s_ = std::max(arrival_s_, time_s + duration + margin_s_);
  }
}

}  // namespace vergence::control

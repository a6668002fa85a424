// The servo motion model: which frames show the head at rest, and where it was in the others.
#include "vergence/control/settle_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vergence::control {

namespace {
constexpr double kMaestroUpdateS = 0.010;  // the Maestro changes its pulses every 10 ms
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

SettleModel::SettleModel(const ServosConfig& servos, double margin_s)
    : servos_(servos), margin_s_(margin_s) {
  reset({}, 0);
}

void SettleModel::reset(const rig::JointPositions& positions, double time_s) {
  for (int i = 0; i < 4; ++i) {
    moves_[i].clear();
    Move rest;
    rest.from = rest.to = positions[i];
    rest.start_s = rest.settle_s = time_s;
    moves_[i].push_back(rest);
  }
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

// The horn's profile: it accelerates at the Maestro's limit (if any) up to the lower of the
// Maestro's speed and its own slew rate, cruises, and decelerates the same way.
SettleModel::Move SettleModel::makeMove(const JointConfig& joint, double from, double to,
                                        double time_s, double margin_s) {
  Move m;
  m.from = from;
  m.to = to;
  m.start_s = time_s;
  const double q = joint.qus_per_degree;
  const double pulse_speed = joint.speed_deg_s > 0 ? joint.speed_deg_s * q : kInf;
  const double horn_speed = joint.servo_speed_deg_s > 0 ? joint.servo_speed_deg_s * q : kInf;
  m.top_speed = std::min(pulse_speed, horn_speed);
  m.accel = joint.accel_deg_s2 > 0 ? joint.accel_deg_s2 * q : kInf;
  const double d = std::abs(to - from);
  if (std::isinf(m.top_speed) && std::isinf(m.accel)) {
    m.duration_s = 0;
  } else if (std::isinf(m.accel)) {
    m.duration_s = d / m.top_speed;
  } else if (std::isinf(m.top_speed) || d < m.top_speed * m.top_speed / m.accel) {
    m.duration_s = 2 * std::sqrt(d / m.accel);
  } else {
    m.duration_s = d / m.top_speed + m.top_speed / m.accel;
  }
  const double travel = std::max(m.duration_s + kMaestroUpdateS, travelTimeS(joint, to - from));
  m.settle_s = time_s + travel + margin_s;
  return m;
}

// The distance covered `elapsed_s` into a move, as a share of the whole (0..1).
double SettleModel::progress(const Move& m, double elapsed_s) {
  if (elapsed_s <= 0) return 0;
  if (m.duration_s <= 0 || elapsed_s >= m.duration_s) return 1;
  const double d = std::abs(m.to - m.from);
  if (d <= 0) return 1;
  double x = 0;
  if (std::isinf(m.accel)) {
    x = m.top_speed * elapsed_s;
  } else {
    const double t = elapsed_s, T = m.duration_s, a = m.accel;
    const double ramp = std::min(T / 2, std::isinf(m.top_speed) ? kInf : m.top_speed / a);
    const double v = a * ramp;
    if (t < ramp) {
      x = 0.5 * a * t * t;
    } else if (t <= T - ramp) {
      x = 0.5 * a * ramp * ramp + v * (t - ramp);
    } else {
      x = d - 0.5 * a * (T - t) * (T - t);
    }
  }
  return std::clamp(x / d, 0.0, 1.0);
}

const SettleModel::Move* SettleModel::moveAt(int joint, double time_s) const {
  const auto& list = moves_[joint];
  // The latest move started by then; before the history, the oldest one's start.
  for (auto it = list.rbegin(); it != list.rend(); ++it) {
    if (it->start_s <= time_s) return &*it;
  }
  return &list.front();
}

double SettleModel::positionAt(Joint joint, double time_s) const {
  const Move& m = *moveAt(static_cast<int>(joint), time_s);
  return m.from + (m.to - m.from) * progress(m, time_s - m.start_s);
}

double SettleModel::speedAt(Joint joint, double time_s) const {
  constexpr double h = 0.001;
  return std::abs(positionAt(joint, time_s + h) - positionAt(joint, time_s - h)) / (2 * h);
}

double SettleModel::lagQus(Joint joint, double time_s, double slowdown) const {
  const Move& m = *moveAt(static_cast<int>(joint), time_s);
  const double elapsed = time_s - m.start_s;
  const double lag = progress(m, elapsed) - progress(m, elapsed / std::max(1.0, slowdown));
  return std::abs(m.to - m.from) * lag;
}

double SettleModel::spreadQus(Joint joint, double from_s, double to_s) const {
  if (to_s < from_s) std::swap(from_s, to_s);
  // Each move is monotonic and the next starts where the last one was: the extremes lie at
  // the window's ends or where a move starts inside it.
  double low = positionAt(joint, from_s), high = low;
  const auto consider = [&](double t) {
    const double p = positionAt(joint, t);
    low = std::min(low, p);
    high = std::max(high, p);
  };
  consider(to_s);
  for (const Move& m : moves_[static_cast<int>(joint)]) {
    if (m.start_s > from_s && m.start_s < to_s) consider(m.start_s);
  }
  return high - low;
}

bool SettleModel::restingOver(double from_s, double to_s) const {
  if (to_s < from_s) std::swap(from_s, to_s);
  for (const auto& list : moves_) {
    for (const Move& m : list) {
      if (m.settle_s <= m.start_s) continue;  // a rest, not a move
      if (m.start_s <= to_s && m.settle_s > from_s) return false;
    }
  }
  return true;
}

void SettleModel::commanded(const rig::JointPositions& targets, double time_s) {
  for (Joint joint : kAllJoints) {
    const int i = static_cast<int>(joint);
    auto& list = moves_[i];
    if (std::abs(targets[i] - list.back().to) < 0.5) continue;
    const double from = positionAt(joint, time_s);
    list.push_back(makeMove(servos_.joint(joint), from, targets[i], time_s, margin_s_));
    arrival_s_ = std::max(arrival_s_, list.back().settle_s);
    // Forget moves over long before now, keeping the one in force then.
    while (list.size() > 1 && list[1].start_s < time_s - kHistoryS) list.pop_front();
  }
}

}  // namespace vergence::control

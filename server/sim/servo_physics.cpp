// A Maestro channel and its servo in simulated time. The pulse changes at the Maestro's 10 ms
// updates when speed or acceleration limited; the horn moves continuously between them.
#include "vergence/sim/servo_physics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vergence::sim {
namespace {
double sign(double x) {
  return x < 0 ? -1.0 : 1.0;
}
// An acceleration unit is 1 qus per 10 ms per 80 ms: per 10 ms update, 1/8 qus per update.
constexpr double kUpdatesPerAccelPeriod = 8.0;
}  // namespace

ServoPhysics::ServoPhysics(const ServoPhysicsParams& params, double start_time_s)
    : params_(params),
      time_s_(start_time_s),
      next_tick_(firstTickAfter(start_time_s)),
      target_qus_(params.initial_qus),
      pulse_qus_(params.initial_qus),
      horn_qus_(params.initial_qus != 0 ? params.initial_qus : params.neutral_qus) {}

// Division by 0.01 is inexact, so the floor is only a first guess.
std::int64_t ServoPhysics::firstTickAfter(double time_s) {
  auto index = static_cast<std::int64_t>(std::floor(time_s / kUpdatePeriodS));
  while (static_cast<double>(index) * kUpdatePeriodS <= time_s) ++index;
  while (index > 0 && static_cast<double>(index - 1) * kUpdatePeriodS > time_s) --index;
  return index;
}

void ServoPhysics::setTarget(int target_qus) {
  target_qus_ = target_qus;
  // Off stops the pulses at once; coming out of off the Maestro cannot know where the horn
  // is, so it starts at the target without ramping; unlimited channels jump.
  if (target_qus == 0 || pulse_qus_ == 0 || (speed_ == 0 && accel_ == 0)) {
    pulse_qus_ = target_qus;
    velocity_ = 0;
  }
}

void ServoPhysics::setSpeed(int speed_units) {
  speed_ = std::max(0, speed_units);
}
void ServoPhysics::setAcceleration(int accel_units) {
  accel_ = std::clamp(accel_units, 0, 255);
}

int ServoPhysics::pulse() const {
  return static_cast<int>(std::lround(pulse_qus_));
}

bool ServoPhysics::pulseMoving() const {
  return target_qus_ != 0 && pulse_qus_ != target_qus_;
}

void ServoPhysics::advanceTo(double time_s) {
  while (time_s > time_s_) {
    if (settled()) {
      time_s_ = time_s;
      next_tick_ = std::max(next_tick_, firstTickAfter(time_s));
      return;
    }
    const double tick = tickTime(next_tick_);
    if (tick > time_s) {
      moveHorn(time_s - time_s_);
      time_s_ = time_s;
      return;
    }
    moveHorn(tick - time_s_);
    time_s_ = tick;
    tickPulse();
    ++next_tick_;
  }
}

// One Maestro update: step the pulse toward the target within the speed limit, and with an
// acceleration limit ramp the speed up and down again so it can stop at the target.
void ServoPhysics::tickPulse() {
  if (!pulseMoving()) {
    velocity_ = 0;
    return;
  }
  if (speed_ == 0 && accel_ == 0) {
    pulse_qus_ = target_qus_;
    return;
  }
  const double remaining = target_qus_ - pulse_qus_;
  const double dir = sign(remaining);
  const double distance = std::abs(remaining);
  const double top = speed_ > 0 ? speed_ : std::numeric_limits<double>::infinity();
  double v = velocity_ * dir;  // speed toward the target; negative while still moving away
  if (accel_ == 0) {
    v = top;
  } else {
    const double a = accel_ / kUpdatesPerAccelPeriod;
    v += a;
    if (v > 0) v = std::min({v, top, std::sqrt(2.0 * a * distance)});
  }
  if (v >= distance) {
    pulse_qus_ = target_qus_;
    velocity_ = 0;
    return;
  }
  pulse_qus_ += dir * v;
  velocity_ = dir * v;
}

// The horn moves toward the pulse at its slew rate and stops where the pulse falls inside its
// deadband (half the width either side), so it rests up to half a width short of the pulse.
void ServoPhysics::moveHorn(double dt_s) {
  if (pulse_qus_ == 0) {
    horn_moving_ = false;  // limp: it stays where it is
    return;
  }
  const double half = params_.deadband_qus / 2.0;
  const double error = pulse_qus_ - horn_qus_;
  if (std::abs(error) <= half || error == 0) {
    horn_moving_ = false;
    return;
  }
  horn_moving_ = true;
  const double step = params_.slew_deg_s * params_.qus_per_degree * dt_s;
  // A millionth of a qus of rounding left over is arrival, not another step.
  if (step >= std::abs(error) - half - 1e-6) {
    horn_qus_ = pulse_qus_ - sign(error) * half;
    horn_moving_ = false;
    return;
  }
  horn_qus_ += sign(error) * step;
}

bool ServoPhysics::settled() const {
  if (pulseMoving()) return false;
  if (pulse_qus_ == 0) return true;
  const double error = std::abs(pulse_qus_ - horn_qus_);
  return error == 0 || error <= params_.deadband_qus / 2.0;
}

}  // namespace vergence::sim

// One Maestro channel and the servo on it, in simulated time: the pulse the Maestro sends
// (jumping to the target, or ramping under its speed / acceleration limits in 10 ms updates)
// and the horn that follows that pulse at a bounded slew rate, with a deadband.
#pragma once

#include <cstdint>

namespace vergence::sim {

struct ServoPhysicsParams {
  double qus_per_degree = 44.8;  // converts the horn's slew from degrees to qus
  double slew_deg_s = 500;       // the horn's top speed (HXT900: 0.12 s per 60 deg)
  double deadband_qus = 0;       // total width; a resting horn ignores changes below half of it
  int initial_qus = 5984;        // pulse and horn at power-up (0: pulses off, horn at neutral_qus)
  int neutral_qus = 5984;        // where a limp horn rests when initial_qus is 0
  int min_qus = 3968;            // the channel limits stored in the Maestro's own settings
  int max_qus = 8000;
  int home_qus = 0;  // Go Home target; 0 = pulses off (the Maestro's default "Off")
};

class ServoPhysics {
 public:
  // The Maestro updates its outputs every 10 ms; speed and acceleration are per update.
  static constexpr double kUpdatePeriodS = 0.010;

  explicit ServoPhysics(const ServoPhysicsParams& params, double start_time_s = 0);

  // The Maestro's commands, taking effect at the current time(); the caller advances first.
  // `target_qus` is used as given (the Maestro clamps before this); 0 = pulses off.
  void setTarget(int target_qus);
  void setSpeed(int speed_units);         // qus per 10 ms, 0 = unlimited
  void setAcceleration(int accel_units);  // qus per 10 ms per 80 ms, 0 = unlimited

  // Moves time forward to `time_s` (never back: an earlier time is ignored).
  void advanceTo(double time_s);
  void advance(double dt_s) { advanceTo(time_s_ + dt_s); }

  double time() const { return time_s_; }
  int target() const { return target_qus_; }
  // The pulse width now (what Get Position reports), 0 when off.
  int pulse() const;
  // Where the horn is, as the pulse (qus) that would hold it there.
  double horn() const { return horn_qus_; }
  bool pulseMoving() const;  // the Maestro is still ramping toward the target
  bool hornMoving() const { return horn_moving_; }
  const ServoPhysicsParams& params() const { return params_; }

 private:
  void tickPulse();
  void moveHorn(double dt_s);
  bool settled() const;
  static std::int64_t firstTickAfter(double time_s);
  double tickTime(std::int64_t index) const { return static_cast<double>(index) * kUpdatePeriodS; }

  ServoPhysicsParams params_;
  double time_s_;
  std::int64_t next_tick_;  // index of the next 10 ms update (absolute, deterministic)
  int target_qus_;
  double pulse_qus_;     // fractional while ramping; 0 = off
  double velocity_ = 0;  // qus per update, signed
  int speed_ = 0;
  int accel_ = 0;
  double horn_qus_;
  bool horn_moving_ = false;
};

}  // namespace vergence::sim

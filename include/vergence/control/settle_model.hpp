// When the horns will have arrived: a motion model per joint (the Maestro's speed and
// acceleration ramp when set, the servo's own slew rate, a settle margin). Get Position tells
// only the pulse and Get Moving State is unreliable on the Micro Maestro, so this is primary.
#pragma once

#include <array>

#include "vergence/config/config.hpp"
#include "vergence/rig/servo_controller.hpp"

namespace vergence::control {

class SettleModel {
 public:
  SettleModel(const ServosConfig& servos, double margin_s);

  // Where the horns are assumed to start (power-up, recenter).
  void reset(const rig::JointPositions& positions, double time_s);
  // New targets sent at `time_s`.
  void commanded(const rig::JointPositions& targets, double time_s);
  // The time by which every horn has arrived and settled.
  double arrivalTime() const { return arrival_s_; }
  // A frame exposed at `exposure_s` shows the head at rest on its targets.
  bool settledAt(double exposure_s) const { return exposure_s >= arrival_s_; }
  void setMargin(double margin_s) { margin_s_ = margin_s; }
  // The modelled horn position (qus) of a joint at a time.
  double positionAt(Joint joint, double time_s) const;

  // Seconds for one joint to travel `distance_qus` under its limits (no margin).
  static double travelTimeS(const JointConfig& joint, double distance_qus);

 private:
  struct Move {
    double from = 0, to = 0, start_s = 0, duration_s = 0;
  };
  ServosConfig servos_;
  double margin_s_;
  std::array<Move, 4> moves_{};
  double arrival_s_ = 0;
};

}  // namespace vergence::control

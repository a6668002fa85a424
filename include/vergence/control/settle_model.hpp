// When the horns will have arrived, and where each one is at any moment: a motion model per
// joint (the Maestro's speed and acceleration ramp when set, the servo's own slew rate, a
// settle margin) with a short history of the moves sent, so that a frame exposed a while ago
// (a camera with latency) is placed against the moves that were under way then. Get Position
// tells only the pulse and Get Moving State is unreliable on the Micro Maestro, so this is
// primary.
#pragma once

#include <array>
#include <deque>

#include "vergence/config/config.hpp"
#include "vergence/rig/servo_controller.hpp"

namespace vergence::control {

class SettleModel {
 public:
  // Moves older than this are forgotten (no camera is that late).
  static constexpr double kHistoryS = 3.0;
  // How far the model's timing may be off (the Maestro's update, the serial line, the servo's
  // own pulse period): a moving joint is placed to within its travel over this much time.
  static constexpr double kTimingJitterS = 0.010;

  SettleModel(const ServosConfig& servos, double margin_s);

  // Where the horns are assumed to start (power-up, recenter).
  void reset(const rig::JointPositions& positions, double time_s);
  // New targets sent at `time_s`.
  void commanded(const rig::JointPositions& targets, double time_s);
  // The time by which every horn has arrived and settled.
  double arrivalTime() const { return arrival_s_; }
  // A frame exposed at `exposure_s` shows the head at rest on its targets.
  bool settledAt(double exposure_s) const { return exposure_s >= arrival_s_; }
  // No joint moved or settled at any time within [from_s, to_s].
  bool restingOver(double from_s, double to_s) const;
  void setMargin(double margin_s) { margin_s_ = margin_s; }
  double margin() const { return margin_s_; }
  // The modelled horn position (qus) of a joint at a time, the moves' history included.
  double positionAt(Joint joint, double time_s) const;
  // How far the joint travels within [from_s, to_s] (largest minus smallest position, qus).
  double spreadQus(Joint joint, double from_s, double to_s) const;
  // The joint's modelled speed at a time (qus/s, unsigned).
  double speedAt(Joint joint, double time_s) const;
  // How far behind the modelled position a horn `slowdown` times slower than modelled would
  // be at a time (qus, unsigned): the model's error on a head whose servos are slower than
  // configured, which is largest mid-move and nothing once even the slower horn has arrived.
  double lagQus(Joint joint, double time_s, double slowdown) const;

  // Seconds for one joint to travel `distance_qus` under its limits (no margin).
  static double travelTimeS(const JointConfig& joint, double distance_qus);

 private:
  // One commanded move of one horn: a trapezoid (or triangle) in position from `from` to `to`.
  struct Move {
    double from = 0, to = 0, start_s = 0;
    double duration_s = 0;  // of the modelled profile
    double settle_s = 0;    // start_s + travel time + margin: settled from here on
    double top_speed = 0;   // qus/s, infinite when the joint jumps
    double accel = 0;       // qus/s^2, infinite when unlimited
  };
  static double progress(const Move& move, double elapsed_s);
  static Move makeMove(const JointConfig& joint, double from, double to, double time_s,
                       double margin_s);
  const Move* moveAt(int joint, double time_s) const;

  ServosConfig servos_;
  double margin_s_;
  std::array<std::deque<Move>, 4> moves_{};  // oldest first; never empty after reset()
  double arrival_s_ = 0;
};

}  // namespace vergence::control

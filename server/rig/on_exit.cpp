// The stop sequence of servos.on_exit, written once against the ServoController interface.
#include "vergence/rig/on_exit.hpp"

#include <algorithm>
#include <cmath>

namespace vergence::rig {

namespace {
constexpr double kPollPeriodS = 0.02;
constexpr double kMaxNeutralWaitS = 3.0;  // never hold a shutdown longer than this
constexpr double kSettleMarginS = 0.1;

// Get Position tells when the pulses have arrived (speed limits ramp them); the horns follow
// at their own slew rate, which no command reports, so that part is estimated.
void moveToNeutralAndWait(ServoDevice& servos, const ServosConfig& config, const Clock& clock) {
  const JointPositions before = servos.lastTargets();
  JointPositions neutral{};
  double horn_travel_s = 0;
  for (Joint joint : kAllJoints) {
    const JointConfig& j = config.joint(joint);
    const int i = static_cast<int>(joint);
    neutral[i] = j.neutral_qus;
    const double from = before[i] != 0 ? before[i] : j.min_qus;  // off: the horn could be anywhere
    const double rate = j.servo_speed_deg_s * j.qus_per_degree;
    if (rate > 0) horn_travel_s = std::max(horn_travel_s, std::abs(j.neutral_qus - from) / rate);
  }
  if (!servos.setTargets(neutral)) return;
  const double deadline = clock.now() + kMaxNeutralWaitS;
  auto arrived = [&] {
    return std::all_of(kAllJoints.begin(), kAllJoints.end(), [&](Joint joint) {
      const auto at = servos.position(joint);
      return at && *at == neutral[static_cast<int>(joint)];
    });
  };
  // Bounded by count too: a simulated clock does not move while we wait on it.
  for (int polls = 0; !arrived() && clock.now() < deadline && polls < kMaxNeutralWaitS / kPollPeriodS; ++polls) {
    clock.sleepUntil(clock.now() + kPollPeriodS);
  }
  clock.sleepUntil(std::min(deadline, clock.now() + horn_travel_s + kSettleMarginS));
}
}  // namespace

void applyOnExit(ServoDevice& servos, const ServosConfig& config, const Clock& clock) {
  switch (config.on_exit) {
    case OnExit::Hold:
      return;
    case OnExit::Neutral:
      moveToNeutralAndWait(servos, config, clock);
      [[fallthrough]];
    case OnExit::Off:
      servos.relax();
      return;
  }
}

void applyOnExit(ServoController& servos, const ServosConfig& config, const Clock& clock) {
  // Hold too goes through the writer: a target handed over but not yet written is dropped,
  // so the head stays where it is.
  servos.withDevice([&](ServoDevice& device) { applyOnExit(device, config, clock); });
}

}  // namespace vergence::rig

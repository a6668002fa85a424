// Read the pulses back as a move arrives; a stable difference is a stored limit of the Maestro.
#include "vergence/loop/pulse_readback.hpp"

#include <algorithm>
#include <string>

#include "vergence/log/log.hpp"

namespace vergence::loop {

PulseReadback::PulseReadback(const ServosConfig& servos) : servos_(servos) {}

void PulseReadback::restart() {
  for_ = {};
  requested_ = retry_ = done_ = confirming_ = false;
  waited_ = reads_ = 0;
  previous_.reset();
}

// A joint that is off (0) commands nothing to compare; a pulse of 0 where one was commanded
// is not a limit (the device was switched off behind our back) and is not adopted.
bool PulseReadback::matches(const rig::JointPositions& targets, const rig::JointPositions& pulses) {
  for (int i = 0; i < 4; ++i) {
    if (targets[i] != 0 && pulses[i] != 0 && pulses[i] != targets[i]) return false;
  }
  return true;
}

PulseReadback::Adoption PulseReadback::adoption(const rig::JointPositions& targets,
                                                const rig::JointPositions& pulses, bool held) {
  Adoption adopt{targets, held};
  for (int i = 0; i < 4; ++i) {
    if (targets[i] != 0 && pulses[i] != 0) adopt.positions[i] = pulses[i];
  }
  return adopt;
}

void PulseReadback::recordLimits(const rig::JointPositions& targets,
                                 const rig::JointPositions& pulses) {
  for (Joint joint : kAllJoints) {
    const int i = static_cast<int>(joint);
    if (targets[i] == 0 || pulses[i] == 0 || pulses[i] == targets[i]) continue;
    const bool upper = pulses[i] < targets[i];
    const JointConfig& j = servos_.joint(joint);
    const StoredLimit found{joint, j.channel,  pulses[i],
                            upper, targets[i], upper ? j.max_qus : j.min_qus};
    auto same = std::find_if(limits_.begin(), limits_.end(), [&](const StoredLimit& l) {
      return l.joint == joint && l.upper == upper;
    });
    if (same != limits_.end()) {
      *same = found;
      continue;
    }
    limits_.push_back(found);
    log::warn("servos", std::string("the Maestro clamps ") + jointName(joint) + " (channel " +
                            std::to_string(j.channel) + ") at " + std::to_string(pulses[i]) +
                            " qus, its stored " + (upper ? "maximum" : "minimum") +
                            "; the configuration allows " + std::to_string(found.configured_qus) +
                            " and the loop asked for " + std::to_string(targets[i]) +
                            ": the loop now uses the pulse the Maestro really sends");
  }
}

void PulseReadback::narrow(ServosConfig& servos) const {
  for (const StoredLimit& limit : limits_) {
    JointConfig& j = servos.joint(limit.joint);
    if (limit.upper) {
      j.max_qus = std::clamp(limit.limit_qus, j.min_qus, j.max_qus);
    } else {
      j.min_qus = std::clamp(limit.limit_qus, j.min_qus, j.max_qus);
    }
  }
}

void PulseReadback::judge(const rig::JointPositions& targets, const rig::JointPositions& pulses,
                          std::optional<Adoption>& adopt) {
  requested_ = false;
  if (matches(targets, pulses)) {
    done_ = true;
  } else if (previous_ && *previous_ == pulses) {
    done_ = true;  // at rest, and not where it was sent: a limit
    recordLimits(targets, pulses);
    adopt = adoption(targets, pulses, false);
  } else {
    previous_ = pulses;  // still moving, or a limit: a second read a frame later tells
    retry_ = true;
    done_ = ++reads_ >= kMaxReads;
  }
}

std::optional<PulseReadback::Adoption> PulseReadback::update(rig::ServoController& servos,
                                                             const rig::JointPositions& targets,
                                                             bool settled,
                                                             bool settled_by_next_frame) {
  if (targets != for_) {
    restart();
    for_ = targets;
  }
  std::optional<Adoption> adopt;
  const bool ask = !done_ && !requested_ && (retry_ || settled_by_next_frame || settled);
  retry_ = false;
  if (ask) {
    servos.requestReadback();
    requested_ = true;
    waited_ = 0;
  }
  // Taken after asking: a writer without a thread has already answered.
  if (const auto readback = servos.takeReadback(); readback && readback->for_targets == targets) {
    answering_ = true;
    if (readback->held) {
      if (!matches(targets, readback->positions))
        adopt = adoption(targets, readback->positions, true);
      done_ = true;
      requested_ = false;
    } else {
      judge(targets, readback->positions, adopt);
    }
  } else if (requested_ && !ask && settled && ++waited_ > kMaxWaitFrames) {
    answering_ = false;  // a silent device: go on without the answer, and stop waiting for one
    requested_ = false;
    done_ = true;
  }
  confirming_ = settled && !done_ && answering_ && !adopt;
  return adopt;
}

}  // namespace vergence::loop

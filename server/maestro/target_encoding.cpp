// Clamping and encoding of joint targets, shared by the real and the simulated controllers so
// both send exactly the same bytes.
#include "vergence/maestro/target_encoding.hpp"

#include <algorithm>
#include <utility>
#include <vector>

#include "vergence/maestro/units.hpp"

namespace vergence::maestro {

Framing framingOf(const ServosConfig& config) {
  return Framing{config.protocol, config.device_number};
}

int clampTarget(const JointConfig& joint, int target_qus) {
  if (target_qus == 0) return 0;
  return std::clamp(target_qus, joint.min_qus, joint.max_qus);
}

rig::JointPositions clampTargets(const ServosConfig& config, const rig::JointPositions& targets) {
  rig::JointPositions clamped{};
  for (Joint joint : kAllJoints) {
    const int i = static_cast<int>(joint);
    clamped[i] = clampTarget(config.joint(joint), targets[i]);
  }
  return clamped;
}

Bytes encodeTargets(const ServosConfig& config, const rig::JointPositions& clamped) {
  const Framing framing = framingOf(config);
  std::vector<std::pair<int, int>> by_channel;  // (channel, target)
  for (Joint joint : kAllJoints)
    by_channel.emplace_back(config.joint(joint).channel, clamped[static_cast<int>(joint)]);
  std::sort(by_channel.begin(), by_channel.end());

  Bytes bytes;
  auto append = [&bytes](const Bytes& command) {
    bytes.insert(bytes.end(), command.begin(), command.end());
  };
  if (!hasSetMultipleTargets(config.model)) {
    for (const auto& [channel, target] : by_channel)
      append(encodeSetTarget(framing, channel, target));
    return bytes;
  }
  // Runs of contiguous channels go in one Set Multiple Targets; a lone channel in Set Target.
  std::size_t start = 0;
  while (start < by_channel.size()) {
    std::size_t end = start + 1;
    while (end < by_channel.size() && by_channel[end].first == by_channel[end - 1].first + 1) ++end;
    if (end - start == 1) {
      append(encodeSetTarget(framing, by_channel[start].first, by_channel[start].second));
    } else {
      std::vector<int> run;
      for (std::size_t i = start; i < end; ++i) run.push_back(by_channel[i].second);
      append(encodeSetMultipleTargets(framing, by_channel[start].first, run));
    }
    start = end;
  }
  return bytes;
}

Bytes encodeLimits(const ServosConfig& config) {
  const Framing framing = framingOf(config);
  Bytes bytes;
  for (Joint joint : kAllJoints) {
    const JointConfig& j = config.joint(joint);
    const Bytes speed =
        encodeSetSpeed(framing, j.channel, speedUnits(j.speed_deg_s, j.qus_per_degree));
    const Bytes accel = encodeSetAcceleration(framing, j.channel,
                                              accelerationUnits(j.accel_deg_s2, j.qus_per_degree));
    bytes.insert(bytes.end(), speed.begin(), speed.end());
    bytes.insert(bytes.end(), accel.begin(), accel.end());
  }
  return bytes;
}

}  // namespace vergence::maestro

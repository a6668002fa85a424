// Joint names and the seed's default servo set.
#include "vergence/config/config.hpp"

#include <cstring>
#include <filesystem>

namespace vergence {

const char* jointName(Joint joint) {
  switch (joint) {
    case Joint::Pan: return "pan";
    case Joint::Tilt: return "tilt";
    case Joint::Left: return "left";
    case Joint::Right: return "right";
  }
  return "?";
}

std::optional<Joint> jointFromName(const std::string& name) {
  for (Joint joint : kAllJoints) {
    if (name == jointName(joint)) return joint;
  }
  return std::nullopt;
}

std::optional<std::string> replayFolder(const std::string& source) {
  if (source.rfind(kReplayPrefix, 0) != 0) return std::nullopt;
  return source.substr(std::strlen(kReplayPrefix));
}

std::string Config::recordingsDir() const {
  if (!recordings.dir.empty()) return recordings.dir;
  return (std::filesystem::path(state.dir) / "recordings").string();
}

ServosConfig defaultServos() {
  ServosConfig servos;
  for (Joint joint : kAllJoints) {
    JointConfig& j = servos.joint(joint);
    j.channel = static_cast<int>(joint);
    // The seed's mounting: a face right of centre lowers both eye servos' positions, so in
    // the contract's angles the left eye runs reversed.
    j.direction = joint == Joint::Left ? -1 : 1;
  }
  return servos;
}

}  // namespace vergence

// Servo position <-> joint angle, and the seed's equations 3.1 and 3.3.
#include "vergence/geometry/joint_mapping.hpp"

#include <algorithm>
#include <cmath>

namespace vergence::geometry {

double positionToAngle(const JointConfig& joint, double position_qus) {
  return joint.direction * (position_qus - joint.neutral_qus) / joint.qus_per_degree;
}

double angleToPosition(const JointConfig& joint, double angle_deg) {
  return joint.neutral_qus + joint.direction * angle_deg * joint.qus_per_degree;
}

int clampPosition(const JointConfig& joint, double position_qus, bool* at_limit) {
  // Rounded once, here; the seed truncated the angle to whole degrees before scaling.
  const double rounded = std::round(position_qus);
  const double clamped = std::clamp(rounded, double(joint.min_qus), double(joint.max_qus));
  if (at_limit) *at_limit = std::isnan(rounded) || clamped != rounded;
  if (std::isnan(rounded)) return joint.neutral_qus;
  return static_cast<int>(clamped);
}

int angleToClampedPosition(const JointConfig& joint, double angle_deg, bool* at_limit) {
  return clampPosition(joint, angleToPosition(joint, angle_deg), at_limit);
}

AngleRange angleRange(const JointConfig& joint) {
  const double a = positionToAngle(joint, joint.min_qus);
  const double b = positionToAngle(joint, joint.max_qus);
  return {std::min(a, b), std::max(a, b)};
}

double qusPerDegree(double min_qus, double max_qus, double range_deg) {
  return (max_qus - min_qus) / range_deg;
}

double fovFromWall(double half_visible_width, double distance) {
  return 2.0 * std::atan(half_visible_width / distance) * 180.0 / M_PI;
}

}  // namespace vergence::geometry

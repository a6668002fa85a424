// The calibrated joint mapping: nominal (contract) angle, then scale and offset.
#include "vergence/geometry/joint_calibration.hpp"

#include <algorithm>
#include <cmath>

namespace vergence::geometry {

double physicalAngle(const JointConfig& joint, const JointCalibration& c, double position_qus) {
  return c.scale * positionToAngle(joint, position_qus) + c.offset_deg;
}

double positionForPhysical(const JointConfig& joint, const JointCalibration& c,
                           double physical_deg) {
  return angleToPosition(joint, (physical_deg - c.offset_deg) / c.scale);
}

int clampedPositionForPhysical(const JointConfig& joint, const JointCalibration& c,
                               double physical_deg, bool* at_limit) {
  return clampPosition(joint, positionForPhysical(joint, c, physical_deg), at_limit);
}

AngleRange physicalRange(const JointConfig& joint, const JointCalibration& c) {
  const double a = physicalAngle(joint, c, joint.min_qus);
  const double b = physicalAngle(joint, c, joint.max_qus);
  return {std::min(a, b), std::max(a, b)};
}

double physicalQusPerDegree(const JointConfig& joint, const JointCalibration& c) {
  return joint.qus_per_degree / std::abs(c.scale);
}

}  // namespace vergence::geometry

// A joint as it really is: the contract's nominal mapping (configuration) corrected by what
// calibration learnt, physical = scale * nominal + offset. Every controller works in physical
// angles; the status keeps the contract's nominal angle beside them.
#pragma once

#include "vergence/config/config.hpp"
#include "vergence/geometry/joint_mapping.hpp"

namespace vergence::geometry {

struct JointCalibration {
  double offset_deg = 0;  // the physical angle at the nominal neutral position
  double scale = 1;       // true degrees per commanded (nominal) degree
};

// The physical angle of a position (qus).
double physicalAngle(const JointConfig& joint, const JointCalibration& calibration,
                     double position_qus);
// The exact (unrounded) position that gives a physical angle.
double positionForPhysical(const JointConfig& joint, const JointCalibration& calibration,
                           double physical_deg);
// Rounded and clamped into the joint's limits; `at_limit` as angleToClampedPosition.
int clampedPositionForPhysical(const JointConfig& joint, const JointCalibration& calibration,
                               double physical_deg, bool* at_limit = nullptr);
// The physical angles reachable inside the limits.
AngleRange physicalRange(const JointConfig& joint, const JointCalibration& calibration);
// Positions per physical degree (the nominal figure over the scale).
double physicalQusPerDegree(const JointConfig& joint, const JointCalibration& calibration);

}  // namespace vergence::geometry

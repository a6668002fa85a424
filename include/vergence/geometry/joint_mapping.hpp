// Servo position (quarter-microseconds) <-> joint angle (degrees), in floating point, and the
// seed's calibration formulas: equation 3.3 (qus per degree) and equation 3.1 (FoV from a wall).
#pragma once

#include "vergence/config/config.hpp"

namespace vergence::geometry {

// angle_deg = direction * (position_qus - neutral_qus) / qus_per_degree  (contract)
double positionToAngle(const JointConfig& joint, double position_qus);
// The exact (unrounded) position for an angle; the caller rounds once, at the wire.
double angleToPosition(const JointConfig& joint, double angle_deg);
// Rounded to the nearest qus and clamped into [min_qus, max_qus]. `at_limit` is set when
// the request lay outside the limits.
int angleToClampedPosition(const JointConfig& joint, double angle_deg, bool* at_limit = nullptr);
int clampPosition(const JointConfig& joint, double position_qus, bool* at_limit = nullptr);
// The joint's angle range reachable inside its limits, as {low, high} with low <= high.
struct AngleRange { double low_deg, high_deg; };
AngleRange angleRange(const JointConfig& joint);

// Equation 3.3: qus per degree = (max_qus - min_qus) / range_deg. The seed: (8000-3968)/90 = 44.8.
double qusPerDegree(double min_qus, double max_qus, double range_deg);
// Equation 3.1: FoV = 2 atan(x / z), x half the visible wall width, z the distance to the wall.
double fovFromWall(double half_visible_width, double distance);

}  // namespace vergence::geometry

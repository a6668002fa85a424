// The joint angles that fixate a point: pan and tilt from the inverse kinematics (clamped to
// their ranges), the vergence angles for the pan and tilt actually used, so that a neck at
// its limit still leaves both eyes on the point.
#pragma once

#include <optional>

#include <opencv2/core.hpp>

#include "vergence/control/control_context.hpp"
#include "vergence/geometry/head_kinematics.hpp"

namespace vergence::control {

// With `keep_small_neck_moves`, a pan or tilt change below its deadband is not made (the
// eyes make up for it). nullopt for a point the head cannot look at (behind it).
std::optional<geometry::HeadAngles> aimAt(const ControlContext& context, const cv::Vec3d& point_mm,
                                          const geometry::HeadAngles& current,
                                          bool keep_small_neck_moves);

// A point straight ahead of the head as posed at `pan_deg`, `tilt_deg`, at a depth.
cv::Vec3d pointAhead(const ControlContext& context, double pan_deg, double tilt_deg,
                     double depth_mm);

}  // namespace vergence::control

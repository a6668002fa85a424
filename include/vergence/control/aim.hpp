// The joint angles that fixate a point: pan and tilt from the inverse kinematics (clamped to
// their ranges), the vergence angles for the pan and tilt actually used, so that a neck at
// its limit still leaves both eyes on the point.
#pragma once

#include <optional>

#include <opencv2/core.hpp>

#include "vergence/control/control_context.hpp"
#include "vergence/geometry/head_kinematics.hpp"

namespace vergence::control {

// Which neck joints keep still when their change would be below the deadband (the eyes make
// up for pan; a small tilt error is left for later).
struct KeepSmallNeckMoves {
  bool pan = false, tilt = false;
};

// nullopt for a point the head cannot look at (behind it).
std::optional<geometry::HeadAngles> aimAt(const ControlContext& context, const cv::Vec3d& point_mm,
                                          const geometry::HeadAngles& current,
                                          KeepSmallNeckMoves keep = {});

// A point straight ahead of the head as posed at `pan_deg`, `tilt_deg`, at a depth.
cv::Vec3d pointAhead(const ControlContext& context, double pan_deg, double tilt_deg,
                     double depth_mm);

}  // namespace vergence::control

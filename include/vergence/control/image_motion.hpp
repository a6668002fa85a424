// How far a point seen in an eye moves in the image when the head turns: the tracker's
// prediction has to follow the head's own moves, which its constant-velocity model cannot.
#pragma once

#include <optional>

#include <opencv2/core.hpp>

#include "vergence/control/control_context.hpp"
#include "vergence/geometry/head_kinematics.hpp"

namespace vergence::control {

// The image shift of the point seen at `pixel` by `eye`, assumed at `depth_mm`, when the head
// goes from `from` to `to`. nullopt when the point leaves the front of the camera.
std::optional<cv::Point2d> imageShift(const ControlContext& context, geometry::Eye eye,
                                      cv::Point2d pixel, double depth_mm,
                                      const geometry::HeadAngles& from,
                                      const geometry::HeadAngles& to);

}  // namespace vergence::control

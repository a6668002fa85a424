// The simulated target at one instant, as the renderer draws it: where its board's centre is,
// what it shows and how it is turned from facing the head.
#pragma once

#include <array>
#include <opencv2/core.hpp>

#include "vergence/config/config.hpp"

namespace vergence::sim {

struct TargetView {
  cv::Vec3d position_mm{0, 0, 600};  // head (base) frame
  SimTargetShow show = SimTargetShow::Face;
  std::array<double, 3> orientation_deg{0, 0, 0};  // yaw, pitch, roll (SimTargetConfig)
};

// The axes of a board at `centre_mm` facing the base frame's origin with its rows level (its
// right is the viewer's right, its down the base frame's y made perpendicular to the line of
// sight), then turned by `orientation_deg`: yaw about its down axis (positive: its right edge
// away from the head), pitch about its right axis (positive: its top edge away), roll about its
// normal. Unit vectors in the base frame.
struct BoardAxes {
  cv::Vec3d right, down;
};
BoardAxes facingAxes(const cv::Vec3d& centre_mm, const std::array<double, 3>& orientation_deg);

}  // namespace vergence::sim

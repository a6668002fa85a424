// What the API may ask of a simulated rig: the true state (ground truth) and where the target is.
// Only a simulated rig offers it; on hardware the Rig has none and /api/sim answers 404.
#pragma once

#include <array>
#include <optional>
#include <string>

#include <nlohmann/json_fwd.hpp>
#include <opencv2/core.hpp>

#include "vergence/config/config.hpp"
#include "vergence/geometry/head_kinematics.hpp"

namespace vergence::rig {

struct SimulationState {
  double time_s = 0;
  cv::Vec3d target_mm{0, 0, 0};      // the target board's centre in the head (base) frame
  std::string show = "face";         // face | chessboard
  std::array<double, 3> orientation_deg{0, 0, 0};  // yaw, pitch, roll from facing the head
  double true_depth_mm = 0;          // contract's depth of the target for the physical head
  geometry::HeadAngles physical;     // where the horns really are
  geometry::HeadAngles commanded;    // what the Maestro is sending
  std::string motion;                // fixed | line | circle | figure_eight | random_walk
  std::string profile;               // ideal | seed-like
  // Where the target's centre is in each eye's image (left, right) through the true cameras at
  // the physical angles (pixel edges, as CameraModel); nullopt behind an eye.
  std::array<std::optional<cv::Point2d>, 2> target_px;
};

class SimulationControl {
 public:
  virtual ~SimulationControl() = default;
  virtual SimulationState simulationState() const = 0;
  // Places the target and holds it there (motion becomes fixed).
  virtual void placeTarget(const cv::Vec3d& position_mm) = 0;
  virtual void setTargetMotion(const SimTargetConfig& motion) = 0;
};

}  // namespace vergence::rig

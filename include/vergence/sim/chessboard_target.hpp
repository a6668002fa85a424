// The simulated chessboard the target can show instead of the face (procedure 2): black and
// white squares with a white margin one square wide, its centre on the target point, facing
// the head and turned as the target says. It knows where its inner corners are, for tests.
#pragma once

#include <array>
#include <opencv2/core.hpp>
#include <vector>

#include "vergence/config/config.hpp"
#include "vergence/sim/textured_plane.hpp"

namespace vergence::sim {

class ChessboardTarget {
 public:
  // Throws std::invalid_argument naming sim.chessboard for a board that cannot be drawn.
  explicit ChessboardTarget(const SimChessboardConfig& config, int texels_per_square = 40);

  TexturedPlane planeAt(const cv::Vec3d& centre_mm,
                        const std::array<double, 3>& orientation_deg) const;
  // The inner corners in the base frame, row by row from the top-left as the head sees the
  // board unturned (columns x rows of them).
  std::vector<cv::Vec3d> innerCorners(const cv::Vec3d& centre_mm,
                                      const std::array<double, 3>& orientation_deg) const;
  const SimChessboardConfig& config() const { return config_; }

 private:
  SimChessboardConfig config_;
  int texels_per_square_;
  TexturedPlane plane_;  // texture and pyramid, placed per frame by planeAt
};

}  // namespace vergence::sim

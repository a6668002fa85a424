// A target board's axes: facing the head, then turned.
#include "vergence/sim/target_view.hpp"

#include <cmath>
#include <opencv2/calib3d.hpp>

namespace vergence::sim {

namespace {

cv::Matx33d turn(const cv::Vec3d& axis, double deg) {
  cv::Matx33d r;
  cv::Rodrigues(axis * (deg * M_PI / 180.0), r);
  return r;
}

}  // namespace

BoardAxes facingAxes(const cv::Vec3d& centre_mm, const std::array<double, 3>& orientation_deg) {
  const double distance = cv::norm(centre_mm);
  const cv::Vec3d away = distance > 1e-9 ? centre_mm / distance : cv::Vec3d(0, 0, 1);
  cv::Vec3d down = cv::Vec3d(0, 1, 0) - away * away[1];
  if (cv::norm(down) < 1e-9) down = cv::Vec3d(0, 0, 1);  // looking straight up or down
  down /= cv::norm(down);
  // The board's right is the viewer's right: (right, down, away) is right-handed as the base
  // frame (x right, y down, z forward) is.
  const cv::Vec3d right = down.cross(away);
  // In the board's own frame (x right, y down, z away): a turn about y by -yaw carries x toward
  // +z (right edge away), one about x by -pitch carries -y toward +z (top edge away).
  const cv::Matx33d local = turn({0, 1, 0}, -orientation_deg[0]) *
                            turn({1, 0, 0}, -orientation_deg[1]) *
                            turn({0, 0, 1}, orientation_deg[2]);
  const cv::Matx33d frame(right[0], down[0], away[0], right[1], down[1], away[1], right[2], down[2],
                          away[2]);
  const cv::Matx33d axes = frame * local;
  return {{axes(0, 0), axes(1, 0), axes(2, 0)}, {axes(0, 1), axes(1, 1), axes(2, 1)}};
}

}  // namespace vergence::sim

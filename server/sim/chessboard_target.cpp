// Drawing the chessboard's texture once and placing it per frame.
#include "vergence/sim/chessboard_target.hpp"

#include <stdexcept>

#include "vergence/sim/target_view.hpp"

namespace vergence::sim {

namespace {

// A printed board under room light: neither ink nor paper reaches the sensor's limits.
constexpr unsigned char kBlack = 25, kWhite = 230;

// (columns + 1) x (rows + 1) squares and a margin of one square all round; the top-left
// square is black. Square edges fall on texel edges, so inner corners are exact texel edges.
cv::Mat boardTexture(const SimChessboardConfig& c, int texels) {
  const int squares_x = c.columns + 3, squares_y = c.rows + 3;
  cv::Mat texture(squares_y * texels, squares_x * texels, CV_8UC3, cv::Scalar::all(kWhite));
  for (int sy = 1; sy < squares_y - 1; ++sy) {
    for (int sx = 1; sx < squares_x - 1; ++sx) {
      if ((sx + sy) % 2 != 0) continue;
      texture(cv::Rect(sx * texels, sy * texels, texels, texels)).setTo(cv::Scalar::all(kBlack));
    }
  }
  return texture;
}

}  // namespace

ChessboardTarget::ChessboardTarget(const SimChessboardConfig& config, int texels_per_square)
    : config_(config), texels_per_square_(texels_per_square) {
  if (config.columns < 2 || config.rows < 2 || !(config.square_mm > 0)) {
    throw std::invalid_argument(
        "sim.chessboard: needs at least 2x2 inner corners and a positive square_mm");
  }
  if (texels_per_square < 4)
    throw std::invalid_argument("chessboard: at least 4 texels per square");
  plane_ =
      TexturedPlane::make(boardTexture(config, texels_per_square), {0, 0, 0}, {1, 0, 0}, {0, 1, 0});
}

TexturedPlane ChessboardTarget::planeAt(const cv::Vec3d& centre_mm,
                                        const std::array<double, 3>& orientation_deg) const {
  const BoardAxes axes = facingAxes(centre_mm, orientation_deg);
  const double mm_per_texel = config_.square_mm / texels_per_square_;
  TexturedPlane plane = plane_;  // shares the pixels
  plane.u_step = mm_per_texel * axes.right;
  plane.v_step = mm_per_texel * axes.down;
  const cv::Size size = plane_.size();
  plane.origin = centre_mm - 0.5 * size.width * plane.u_step - 0.5 * size.height * plane.v_step;
  return plane;
}

std::vector<cv::Vec3d> ChessboardTarget::innerCorners(
    const cv::Vec3d& centre_mm, const std::array<double, 3>& orientation_deg) const {
  const TexturedPlane plane = planeAt(centre_mm, orientation_deg);
  std::vector<cv::Vec3d> corners;
  // The first inner corner is where the margin's square meets the first two squares.
  for (int r = 0; r < config_.rows; ++r) {
    for (int c = 0; c < config_.columns; ++c) {
      corners.push_back(
          plane.pointAt((c + 2.0) * texels_per_square_, (r + 2.0) * texels_per_square_));
    }
  }
  return corners;
}

}  // namespace vergence::sim

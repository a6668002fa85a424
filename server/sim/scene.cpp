// The room's geometry: where each textured wall and piece of furniture sits in the base frame.
#include "vergence/sim/scene.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "vergence/sim/clutter_painter.hpp"

namespace vergence::sim {

namespace {

// The room's box in the base frame (mm): x right, y down, z forward.
constexpr double kLeft = -2200, kRight = 2200, kCeiling = -1400, kFloor = 1300;
constexpr double kBack = -1500, kFront = 3500;

cv::Size texels(double width_mm, double height_mm) {
  return {static_cast<int>(width_mm / Scene::kMmPerTexturePixel),
          static_cast<int>(height_mm / Scene::kMmPerTexturePixel)};
}

// A wall one texel larger all round than its place in the box, so that neighbouring walls
// overlap at the seams instead of leaving a dotted line of unpainted pixels between them.
TexturedPlane roomWall(const cv::Mat& texture, const cv::Vec3d& origin, const cv::Vec3d& u,
                       const cv::Vec3d& v) {
  cv::Mat padded;
  cv::copyMakeBorder(texture, padded, 1, 1, 1, 1, cv::BORDER_REPLICATE);
  return TexturedPlane::make(padded, origin - u - v, u, v);
}

}  // namespace

Scene Scene::room(unsigned seed) {
  ClutterPainter paint(seed);
  const double s = kMmPerTexturePixel;
  const double width = kRight - kLeft, height = kFloor - kCeiling, depth = kFront - kBack;
  Scene scene;
  auto& p = scene.planes_;
  // Each wall's texture reads left to right as seen from inside the room.
  p.push_back(roomWall(paint.wall(texels(width, height), 7, true), {kLeft, kCeiling, kFront},
                       {s, 0, 0}, {0, s, 0}));
  p.push_back(roomWall(paint.wall(texels(depth, height), 6, false), {kLeft, kCeiling, kBack},
                       {0, 0, s}, {0, s, 0}));
  p.push_back(roomWall(paint.wall(texels(depth, height), 6, true), {kRight, kCeiling, kFront},
                       {0, 0, -s}, {0, s, 0}));
  p.push_back(roomWall(paint.wall(texels(width, height), 4, false), {kRight, kCeiling, kBack},
                       {-s, 0, 0}, {0, s, 0}));
  p.push_back(
      roomWall(paint.floor(texels(width, depth)), {kLeft, kFloor, kFront}, {s, 0, 0}, {0, 0, -s}));
  p.push_back(roomWall(paint.ceiling(texels(width, depth)), {kLeft, kCeiling, kBack}, {s, 0, 0},
                       {0, 0, s}));
  // Furniture: a tall bookcase to the left and a low shelf to the right, in front of the wall.
  p.push_back(TexturedPlane::make(paint.bookshelf(texels(800, 1900)), {-1900, kFloor - 1900, 3000},
                                  {s, 0, 0}, {0, s, 0}));
  p.push_back(TexturedPlane::make(paint.bookshelf(texels(900, 800)), {1000, kFloor - 800, 2700},
                                  {s, 0, 0}, {0, s, 0}));
  return scene;
}

}  // namespace vergence::sim

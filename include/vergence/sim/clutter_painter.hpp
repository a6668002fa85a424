// Paints the room's textures from a seed: painted walls with posters, framed pictures, shelves
// of books, a window, a clock, signs; a plank floor; a tiled ceiling. Edges and texture at many
// scales, as a real room has, so the face detector meets the clutter it meets in real rooms.
#pragma once

#include <opencv2/core.hpp>

namespace vergence::sim {

class ClutterPainter {
 public:
  explicit ClutterPainter(unsigned seed) : rng_(seed == 0 ? 0x9e3779b9u : seed) {}

  // Sizes in texture pixels; the scene maps them to millimetres.
  cv::Mat wall(cv::Size size, int posters, bool with_window);
  cv::Mat floor(cv::Size size);
  cv::Mat ceiling(cv::Size size);
  cv::Mat bookshelf(cv::Size size);

 private:
  cv::Scalar colour(int low = 0, int high = 256);
  cv::Mat paintNoise(cv::Size size, double cell_px, double amplitude);
  void addPaint(cv::Mat& image, cv::Scalar base, double amplitude);
  void poster(cv::Mat& wall, cv::Rect where);
  void picture(cv::Mat& wall, cv::Rect where);
  void window(cv::Mat& wall, cv::Rect where);
  void clock(cv::Mat& wall, cv::Point centre, int radius);
  void sign(cv::Mat& wall, cv::Point where);
  void door(cv::Mat& wall, cv::Rect where);
  cv::Rect freeRect(cv::Size wall, cv::Size size);

  cv::RNG rng_;
};

}  // namespace vergence::sim

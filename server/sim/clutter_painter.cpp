// Procedural room textures. Everything is drawn with OpenCV primitives from one cv::RNG, whose
// sequence is fixed for a seed on every platform.
#include "vergence/sim/clutter_painter.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>

namespace vergence::sim {

cv::Scalar ClutterPainter::colour(int low, int high) {
  return {static_cast<double>(rng_.uniform(low, high)),
          static_cast<double>(rng_.uniform(low, high)),
          static_cast<double>(rng_.uniform(low, high))};
}

// Smooth value noise: random cells blown up with cubic interpolation, in [-amplitude, amplitude].
cv::Mat ClutterPainter::paintNoise(cv::Size size, double cell_px, double amplitude) {
  const cv::Size cells(std::max(2, static_cast<int>(size.width / cell_px)),
                       std::max(2, static_cast<int>(size.height / cell_px)));
  cv::Mat small(cells, CV_32FC1), noise;
  rng_.fill(small, cv::RNG::UNIFORM, -amplitude, amplitude);
  cv::resize(small, noise, size, 0, 0, cv::INTER_CUBIC);
  return noise;
}

// Base colour plus grey value noise, in 16 bit rather than float: rooms are big textures and
// building one should not cost a second of page faults.
void ClutterPainter::addPaint(cv::Mat& image, cv::Scalar base, double amplitude) {
  cv::Mat noise = paintNoise(image.size(), 24, amplitude);
  noise += paintNoise(image.size(), 3, amplitude / 2);
  cv::Mat grey, noise3;
  noise.convertTo(grey, CV_16S);
  cv::merge(std::vector<cv::Mat>{grey, grey, grey}, noise3);
  image.setTo(base);
  cv::add(image, noise3, image, cv::noArray(), CV_8U);
}

cv::Rect ClutterPainter::freeRect(cv::Size wall, cv::Size size) {
  const int x = rng_.uniform(0, std::max(1, wall.width - size.width));
  const int y = rng_.uniform(wall.height / 10,
                             std::max(wall.height / 10 + 1, wall.height * 3 / 5 - size.height / 2));
  return cv::Rect({x, y}, size) & cv::Rect({0, 0}, wall);
}

void ClutterPainter::poster(cv::Mat& wall, cv::Rect where) {
  cv::Mat area = wall(where);
  area.setTo(colour(40, 240));
  for (int i = 0, n = rng_.uniform(3, 9); i < n; ++i) {
    const cv::Point p(rng_.uniform(0, where.width), rng_.uniform(0, where.height));
    const int r = rng_.uniform(3, std::max(4, where.width / 3));
    switch (rng_.uniform(0, 3)) {
      case 0:
        cv::circle(area, p, r, colour(), cv::FILLED, cv::LINE_AA);
        break;
      case 1:
        cv::rectangle(area, cv::Rect(p, cv::Size(r, r * 2 / 3 + 1)), colour(), cv::FILLED);
        break;
      default:
        cv::line(area, p, {rng_.uniform(0, where.width), rng_.uniform(0, where.height)}, colour(),
                 rng_.uniform(1, 5), cv::LINE_AA);
    }
  }
  const std::string words[] = {"EXHIBIT", "1987", "LAB", "JAZZ", "OPEN", "SALE", "MARS", "Vol. 3"};
  cv::putText(area, words[rng_.uniform(0, 8)], {where.width / 10, where.height * 9 / 10},
              cv::FONT_HERSHEY_DUPLEX, where.width / 160.0, colour(0, 80), 1, cv::LINE_AA);
}

// A framed painting: blotches of colour at several scales, the kind of texture in which a
// cascade now and then sees a face.
void ClutterPainter::picture(cv::Mat& wall, cv::Rect where) {
  cv::rectangle(wall, where, colour(20, 120), std::max(2, where.width / 14));
  const int border = std::max(3, where.width / 10);
  const cv::Rect inner(where.x + border, where.y + border, where.width - 2 * border,
                       where.height - 2 * border);
  if (inner.width < 4 || inner.height < 4) return;
  cv::Mat canvas = wall(inner);
  addPaint(canvas, colour(60, 200), 60);
  for (int i = 0, n = rng_.uniform(4, 12); i < n; ++i) {
    const cv::Point p(rng_.uniform(0, inner.width), rng_.uniform(0, inner.height));
    const cv::Size axes(rng_.uniform(2, std::max(3, inner.width / 4)),
                        rng_.uniform(2, std::max(3, inner.height / 4)));
    cv::ellipse(canvas, p, axes, rng_.uniform(0, 180), 0, 360, colour(0, 200), cv::FILLED,
                cv::LINE_AA);
  }
  cv::GaussianBlur(canvas, canvas, {0, 0}, 1.2);
}

void ClutterPainter::window(cv::Mat& wall, cv::Rect where) {
  cv::Mat glass = wall(where);
  addPaint(glass, {235, 215, 190}, 20);  // a bright sky, bluish
  cv::rectangle(wall, where, {230, 230, 230}, 6);
  cv::line(wall, {where.x + where.width / 2, where.y},
           {where.x + where.width / 2, where.y + where.height}, {230, 230, 230}, 5);
  cv::line(wall, {where.x, where.y + where.height / 2},
           {where.x + where.width, where.y + where.height / 2}, {230, 230, 230}, 5);
}

void ClutterPainter::clock(cv::Mat& wall, cv::Point centre, int radius) {
  cv::circle(wall, centre, radius, {245, 245, 245}, cv::FILLED, cv::LINE_AA);
  cv::circle(wall, centre, radius, {30, 30, 30}, 3, cv::LINE_AA);
  for (int h = 0; h < 12; ++h) {
    const double a = h * M_PI / 6;
    const cv::Point2d d(std::cos(a), std::sin(a));
    cv::line(wall, centre + cv::Point(d * radius * 0.8), centre + cv::Point(d * radius * 0.95),
             {20, 20, 20}, 2);
  }
  cv::line(wall, centre, centre + cv::Point(radius / 2, -radius / 3), {10, 10, 10}, 3, cv::LINE_AA);
  cv::line(wall, centre, centre + cv::Point(-radius / 5, -radius * 3 / 4), {10, 10, 10}, 2,
           cv::LINE_AA);
}

void ClutterPainter::sign(cv::Mat& wall, cv::Point where) {
  const std::string words[] = {"EXIT",       "Room 2.14",   "QUIET",
                               "Lab safety", "Meeting 3pm", "No food"};
  const std::string& text = words[rng_.uniform(0, 6)];
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, 0.8, 2, &baseline);
  cv::rectangle(wall,
                cv::Rect(where - cv::Point(6, size.height + 6), size + cv::Size(12, 12 + baseline)),
                colour(180, 256), cv::FILLED);
  cv::putText(wall, text, where, cv::FONT_HERSHEY_SIMPLEX, 0.8, colour(0, 90), 2, cv::LINE_AA);
}

void ClutterPainter::door(cv::Mat& wall, cv::Rect where) {
  cv::Mat panel = wall(where);
  addPaint(panel, colour(60, 160), 12);
  cv::rectangle(wall, where, {40, 40, 40}, 4);
  cv::rectangle(wall, cv::Rect(where.x + 12, where.y + 14, where.width - 24, where.height / 3),
                {50, 50, 50}, 2);
  cv::circle(wall, {where.x + where.width - 14, where.y + where.height / 2}, 5, {200, 200, 200},
             cv::FILLED);
}

cv::Mat ClutterPainter::wall(cv::Size size, int posters, bool with_window) {
  cv::Mat image(size, CV_8UC3);
  addPaint(image, colour(150, 235), 10);
  cv::rectangle(image, cv::Rect(0, size.height - 24, size.width, 24), colour(40, 120),
                cv::FILLED);  // skirting
  if (with_window) window(image, freeRect(size, {size.width / 4, size.height / 3}));
  door(image, cv::Rect(rng_.uniform(0, size.width - 180), size.height - 420, 170, 400) &
                  cv::Rect({0, 0}, size));
  for (int i = 0; i < posters; ++i) {
    const int w = rng_.uniform(50, 150);
    const cv::Rect where = freeRect(size, {w, w * rng_.uniform(8, 16) / 10});
    if (rng_.uniform(0, 2) == 0)
      poster(image, where);
    else
      picture(image, where);
  }
  const cv::Rect shelf = freeRect(size, {size.width / 5, size.height / 4});
  bookshelf(shelf.size()).copyTo(image(shelf));
  clock(image, {rng_.uniform(40, size.width - 40), rng_.uniform(40, size.height / 3)},
        rng_.uniform(18, 34));
  sign(image, {rng_.uniform(10, size.width - 200), rng_.uniform(60, size.height / 2)});
  return image;
}

cv::Mat ClutterPainter::bookshelf(cv::Size size) {
  cv::Mat shelf(size, CV_8UC3, colour(30, 110));
  const int rows = std::max(1, size.height / 55);
  const int row_height = size.height / rows;
  for (int r = 0; r < rows; ++r) {
    int x = 6;
    const int bottom = (r + 1) * row_height - 6;
    while (x < size.width - 8) {
      const int w = rng_.uniform(4, 13), h = rng_.uniform(row_height * 5 / 10, row_height - 10);
      cv::rectangle(shelf, cv::Rect(x, bottom - h, w, h), colour(), cv::FILLED);
      cv::line(shelf, {x, bottom - h}, {x, bottom}, {20, 20, 20}, 1);
      x += w + rng_.uniform(0, 3);
    }
    cv::rectangle(shelf, cv::Rect(0, bottom, size.width, 6), {60, 50, 40}, cv::FILLED);
  }
  return shelf;
}

cv::Mat ClutterPainter::floor(cv::Size size) {
  cv::Mat image(size, CV_8UC3);
  addPaint(image, {70, 110, 150}, 18);  // wood, brownish in BGR
  for (int y = 0; y < size.height; y += 40) {
    cv::line(image, {0, y}, {size.width, y}, {40, 60, 90}, 2);
    for (int x = rng_.uniform(0, 200); x < size.width; x += rng_.uniform(150, 320)) {
      cv::line(image, {x, y}, {x, y + 40}, {40, 60, 90}, 2);
    }
  }
  const cv::Rect rug(size.width / 4, size.height / 5, size.width / 3, size.height / 4);
  cv::Mat rug_area = image(rug);
  addPaint(rug_area, colour(40, 200), 40);
  cv::rectangle(image, rug, colour(0, 120), 10);
  return image;
}

cv::Mat ClutterPainter::ceiling(cv::Size size) {
  cv::Mat image(size, CV_8UC3);
  addPaint(image, {225, 225, 225}, 8);
  for (int x = 0; x < size.width; x += 120)
    cv::line(image, {x, 0}, {x, size.height}, {150, 150, 150}, 2);
  for (int y = 0; y < size.height; y += 120)
    cv::line(image, {0, y}, {size.width, y}, {150, 150, 150}, 2);
  for (int i = 0; i < 6; ++i) {
    const cv::Rect light(rng_.uniform(0, size.width / 120) * 120 + 4,
                         rng_.uniform(0, size.height / 120) * 120 + 4, 112, 232);
    cv::rectangle(image, light & cv::Rect({0, 0}, size), {255, 255, 250}, cv::FILLED);
  }
  return image;
}

}  // namespace vergence::sim

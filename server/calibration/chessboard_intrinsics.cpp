// One eye's intrinsics from chessboard images: corners found and refined per image, then
// calibrateCamera with fx, fy, cx, cy, k1, k2 free, and one pass dropping an outlying board.
#include "vergence/calibration/chessboard_intrinsics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace vergence::calibration {

namespace {

std::string patternName(const ChessboardPattern& p) {
  return std::to_string(p.columns) + "x" + std::to_string(p.rows);
}

std::string sizeName(const cv::Size& s) {
  return std::to_string(s.width) + "x" + std::to_string(s.height);
}

void checkPattern(const ChessboardPattern& p) {
  if (p.columns < 3 || p.rows < 3) {
    throw ChessboardError("pattern " + patternName(p) + ": need at least 3x3 inner corners", {});
  }
  // A square board looks the same turned by 90 degrees: its corners could be numbered from
  // another corner in another view, and the fit would mix them up.
  if (p.columns == p.rows) {
    throw ChessboardError("pattern " + patternName(p) +
                              ": the inner corners must differ in number along the two sides",
                          {});
  }
  if (!(p.square_mm > 0) || !std::isfinite(p.square_mm)) {
    throw ChessboardError("pattern square_mm: must be positive", {});
  }
}

cv::Mat toGrey(const cv::Mat& image) {
  if (image.type() == CV_8UC1) return image;
  cv::Mat grey;
  if (image.type() == CV_8UC3) cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  return grey;
}

// The board's corners on the board's own plane, row by row as findChessboardCorners lists them.
std::vector<cv::Point3f> boardPoints(const ChessboardPattern& p) {
  std::vector<cv::Point3f> points;
  for (int r = 0; r < p.rows; ++r) {
    for (int c = 0; c < p.columns; ++c) {
      points.emplace_back(static_cast<float>(c * p.square_mm), static_cast<float>(r * p.square_mm),
                          0.f);
    }
  }
  return points;
}

// The smallest distance between neighbouring corners: cornerSubPix's window must stay within
// one square, or it pulls toward the next corner.
double cornerSpacing(const std::vector<cv::Point2f>& corners, const ChessboardPattern& p) {
  double spacing = std::numeric_limits<double>::infinity();
  for (int r = 0; r < p.rows; ++r) {
    for (int c = 0; c < p.columns; ++c) {
      const cv::Point2f& a = corners[static_cast<std::size_t>(r * p.columns + c)];
      if (c + 1 < p.columns)
        spacing = std::min(spacing,
                           cv::norm(a - corners[static_cast<std::size_t>(r * p.columns + c + 1)]));
      if (r + 1 < p.rows)
        spacing = std::min(
            spacing, cv::norm(a - corners[static_cast<std::size_t>((r + 1) * p.columns + c)]));
    }
  }
  return spacing;
}

struct Fit {
  cv::Matx33d k;
  std::vector<double> distortion;
  double rms = 0;
  std::vector<double> std_dev;
  std::vector<double> per_view;
};

Fit fit(const std::vector<std::vector<cv::Point2f>>& corners, const ChessboardPattern& p,
        const cv::Size& size) {
  const std::vector<std::vector<cv::Point3f>> object(corners.size(), boardPoints(p));
  Fit f;
  cv::Mat k = cv::Mat::eye(3, 3, CV_64F), d, std_intrinsics, std_extrinsics, per_view;
  std::vector<cv::Mat> rvecs, tvecs;
  // fx, fy, cx, cy, k1, k2: a webcam's lens needs no more, and k3 or tangential terms fitted
  // to a few boards trade against the others and make the model worse outside the boards.
  const int flags = cv::CALIB_FIX_K3 | cv::CALIB_ZERO_TANGENT_DIST;
  f.rms = cv::calibrateCamera(
      object, corners, size, k, d, rvecs, tvecs, std_intrinsics, std_extrinsics, per_view, flags,
      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-12));
  f.k = cv::Matx33d(k);
  d.reshape(1, 1).convertTo(f.distortion, CV_64F);
  std_intrinsics.reshape(1, 1).convertTo(f.std_dev, CV_64F);
  per_view.reshape(1, 1).convertTo(f.per_view, CV_64F);
  return f;
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

}  // namespace

std::vector<cv::Point2f> findChessboard(const cv::Mat& image, const ChessboardPattern& pattern) {
  const cv::Mat grey = toGrey(image);
  std::vector<cv::Point2f> corners;
  if (grey.empty()) return corners;
  const cv::Size inner(pattern.columns, pattern.rows);
  const int flags =
      cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_FAST_CHECK;
  if (!cv::findChessboardCorners(grey, inner, corners, flags)) return {};
  const int half = std::clamp(static_cast<int>(cornerSpacing(corners, pattern) / 2) - 1, 2, 11);
  cv::cornerSubPix(grey, corners, cv::Size(half, half), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 50, 1e-3));
  return corners;
}

ChessboardIntrinsics calibrateFromChessboards(const std::vector<ChessboardImage>& images,
                                              const ChessboardPattern& pattern,
                                              const ChessboardOptions& options) {
  checkPattern(pattern);
  if (images.empty()) throw ChessboardError("no images given", {});

  ChessboardIntrinsics result;
  result.views.resize(images.size());
  std::vector<std::vector<cv::Point2f>> corners;
  std::vector<std::size_t> board_image;  // for each board, its image
  for (std::size_t i = 0; i < images.size(); ++i) {
    ChessboardView& view = result.views[i];
    view.name = images[i].name.empty() ? "image " + std::to_string(i + 1) : images[i].name;
    const cv::Mat& image = images[i].grey;
    if (image.empty()) {
      view.reason = "empty image";
      continue;
    }
    if (image.type() != CV_8UC1 && image.type() != CV_8UC3) {
      view.reason = "not an 8-bit grey or BGR image";
      continue;
    }
    if (result.image_size.empty()) result.image_size = image.size();
    if (image.size() != result.image_size) {
      view.reason = "size " + sizeName(image.size()) + " differs from the first image's " +
                    sizeName(result.image_size);
      continue;
    }
    std::vector<cv::Point2f> found = findChessboard(image, pattern);
    if (found.empty()) {
      view.reason = "no " + patternName(pattern) + " board found";
      continue;
    }
    corners.push_back(std::move(found));
    board_image.push_back(i);
  }

  const int min_boards = std::max(options.min_boards, 3);
  const auto too_few = [&](std::size_t boards, const std::string& why) {
    return ChessboardError(
        "found " + std::to_string(boards) + " " + patternName(pattern) + " board" +
            (boards == 1 ? "" : "s") + " in " + std::to_string(images.size()) + " image" +
            (images.size() == 1 ? "" : "s") + why + "; need at least " + std::to_string(min_boards),
        result.views);
  };
  if (static_cast<int>(corners.size()) < min_boards) throw too_few(corners.size(), "");

  Fit f;
  try {
    f = fit(corners, pattern, result.image_size);
    // One pass against outliers: a board far worse than the rest is more likely a bad
    // detection than a lens that bends there.
    const double typical = median(f.per_view);
    std::vector<std::vector<cv::Point2f>> kept;
    std::vector<std::size_t> kept_image;
    for (std::size_t b = 0; b < corners.size(); ++b) {
      if (f.per_view[b] > options.outlier_ratio * typical &&
          f.per_view[b] > options.min_outlier_px) {
        char text[96];
        std::snprintf(text, sizeof text, "outlier: %.2f px against a median of %.2f px",
                      f.per_view[b], typical);
        result.views[board_image[b]].reason = text;
        result.views[board_image[b]].rms_px = f.per_view[b];
        continue;
      }
      kept.push_back(corners[b]);
      kept_image.push_back(board_image[b]);
    }
    if (kept.size() != corners.size()) {
      if (static_cast<int>(kept.size()) < min_boards) {
        throw too_few(kept.size(), " after dropping " +
                                       std::to_string(corners.size() - kept.size()) + " outlier" +
                                       (corners.size() - kept.size() == 1 ? "" : "s"));
      }
      f = fit(kept, pattern, result.image_size);
      corners = std::move(kept);
      board_image = std::move(kept_image);
    }
  } catch (const cv::Exception& e) {
    throw ChessboardError(std::string("calibrateCamera failed: ") + e.what(), result.views);
  }

  const double fx = f.k(0, 0), fy = f.k(1, 1);
  if (!(fx > 0) || !(fy > 0) || !std::isfinite(fx) || !std::isfinite(fy) || !std::isfinite(f.rms)) {
    throw ChessboardError("calibrateCamera gave no usable model (fx " + std::to_string(fx) +
                              ", fy " + std::to_string(fy) +
                              "): the boards are probably all at the same tilt",
                          result.views);
  }
  for (std::size_t b = 0; b < corners.size(); ++b) {
    ChessboardView& view = result.views[board_image[b]];
    view.used = true;
    view.rms_px = f.per_view[b];
  }
  result.boards_used = static_cast<int>(corners.size());
  result.rms_px = f.rms;
  // OpenCV puts pixel centres at integers; the project's models at half-integers.
  result.camera.fx = fx;
  result.camera.fy = fy;
  result.camera.cx = f.k(0, 2) + 0.5;
  result.camera.cy = f.k(1, 2) + 0.5;
  const auto coefficient = [&](std::size_t i) {
    return i < f.distortion.size() ? f.distortion[i] : 0.0;
  };
  result.camera.distortion = {coefficient(0), coefficient(1), 0.0, 0.0, 0.0};
  const auto deviation = [&](std::size_t i) { return i < f.std_dev.size() ? f.std_dev[i] : 0.0; };
  result.deviation = {deviation(0), deviation(1), deviation(2),
                      deviation(3), deviation(4), deviation(5)};
  return result;
}

}  // namespace vergence::calibration

// Procedure 2, intrinsics from a chessboard: one eye's camera model (fx, fy, cx, cy, k1, k2)
// from grey images of a flat board with a known pattern, by OpenCV's findChessboardCorners,
// cornerSubPix and calibrateCamera. Pure: the images come in, a model and its uncertainty go
// out, with the reason each image was or was not used.
#pragma once

#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "vergence/config/config.hpp"

namespace vergence::calibration {

// The board: inner corners along its rows (columns) and down it (rows), and the square's side.
struct ChessboardPattern {
  int columns = 9;
  int rows = 6;
  double square_mm = 25.0;
};

struct ChessboardOptions {
  // Fewer boards than this is refused: six parameters and each board's own pose need several
  // views at different tilts; with only two or three the focal length trades against distance.
  int min_boards = 5;
  // A board whose own RMS error is this many times the median of the others (and above
  // min_outlier_px) is dropped and the fit repeated once: a corner order flipped between
  // views, a blurred frame.
  double outlier_ratio = 3.0;
  double min_outlier_px = 1.0;
};

struct ChessboardImage {
  std::string name;  // a file name or a frame number, for the report
  cv::Mat grey;      // 8-bit, one channel (a BGR image is converted)
};

struct ChessboardView {
  std::string name;
  bool used = false;
  std::string reason;  // why not used; empty when used
  double rms_px = 0;   // this board's reprojection error under the final model (when found)
};

// One standard deviation of each parameter, as calibrateCamera estimates it from the residuals.
struct IntrinsicsDeviation {
  double fx = 0, fy = 0, cx = 0, cy = 0, k1 = 0, k2 = 0;
};

struct ChessboardIntrinsics {
  // fx fy cx cy in the project's pixel convention (CameraModel: pixel i spans [i, i+1), so the
  // centre of a 640-wide image is 320; OpenCV's is 319.5): cx, cy are OpenCV's plus 0.5.
  // distortion = {k1, k2, 0, 0, 0}: tangential terms and k3 held at zero.
  CameraCalibration camera;
  cv::Size image_size;
  double rms_px = 0;  // over every corner of every used board
  IntrinsicsDeviation deviation;
  std::vector<ChessboardView> views;  // one per input image, in order
  int boards_used = 0;
};

// Too few boards (the message says how many were found, of how many images, and the minimum),
// or images that cannot be used at all (none given, a bad pattern).
class ChessboardError : public std::runtime_error {
 public:
  ChessboardError(const std::string& message, std::vector<ChessboardView> views)
      : std::runtime_error(message), views_(std::move(views)) {}
  const std::vector<ChessboardView>& views() const { return views_; }

 private:
  std::vector<ChessboardView> views_;
};

// The board's inner corners in one image (OpenCV pixel centres), refined to sub-pixel; empty
// when the whole board is not found.
std::vector<cv::Point2f> findChessboard(const cv::Mat& grey, const ChessboardPattern& pattern);

// Throws ChessboardError as above; every image must have the first image's size (others are
// reported and left out).
ChessboardIntrinsics calibrateFromChessboards(const std::vector<ChessboardImage>& images,
                                              const ChessboardPattern& pattern,
                                              const ChessboardOptions& options = {});

}  // namespace vergence::calibration

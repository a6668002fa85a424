// One eye's face track: a Kalman prediction picks the search window and the face sizes worth
// trying; a full-frame search takes over when the window finds nothing or the track is lost.
#pragma once

#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "vergence/config/config.hpp"
#include "vergence/vision/face_detector.hpp"
#include "vergence/vision/face_kalman.hpp"

namespace vergence::vision {

// Where the track expects the face in the current frame.
struct FacePrediction {
  cv::Point2d centre;
  double size = 0;
  cv::Point2d centre_sigma;
  double size_sigma = 0;
};

struct EyeSearch {
  std::vector<Detection> candidates;
  bool tracked = false;        // the candidates came from the tracking window
  std::optional<cv::Rect> window;
  double detect_ms = 0;
};

class FaceTracker {
 public:
  FaceTracker(const DetectorConfig& config, int lost_after_frames);

  // Predicts to `time_s`, searches the window, falls back to the full frame.
  EyeSearch search(const cv::Mat& gray, double time_s);
  // The face the stereo choice took for this eye (nullopt: none this frame).
  void accept(const std::optional<cv::Rect2d>& box);
  // The head moved the image by `delta_px` (known to within `sigma_px`).
  void shift(cv::Point2d delta_px, double sigma_px);
  void reset();

  bool tracking() const { return kalman_.initialised(); }
  std::optional<FacePrediction> prediction() const;
  // The search window for a prediction in a frame of `frame` size (pure; also for benches).
  static cv::Rect windowFor(const FacePrediction& prediction, cv::Size frame);
  static std::pair<int, int> sizeRangeFor(const FacePrediction& prediction);
  FaceDetector& detector() { return detector_; }
  int misses() const { return misses_; }

 private:
  FaceDetector detector_;
  FaceKalman kalman_;
  int lost_after_frames_;
  int misses_ = 0;
  double time_s_ = 0;
};

}  // namespace vergence::vision

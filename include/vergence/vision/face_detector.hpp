// Viola-Jones face detection (OpenCV CascadeClassifier) with the seed's settings as defaults,
// over the whole frame or a window at a range of face sizes.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/objdetect.hpp>

#include "vergence/config/config.hpp"

namespace vergence::vision {

struct Detection {
  cv::Rect box;        // frame pixels
  int neighbours = 0;  // raw detections merged into this box: the detector's confidence
};

class FaceDetector {
 public:
  // Throws std::runtime_error naming the cascade when it cannot be loaded.
  explicit FaceDetector(const DetectorConfig& config);

  // A bare file name is looked up in $VERGENCE_CASCADE_DIR, then the compiled-in folder.
  static std::string resolveCascadePath(const std::string& cascade);

  // The seed's call: the whole grey frame, every size from min_size_px up.
  std::vector<Detection> detectFull(const cv::Mat& gray);
  // Only inside `window` (clipped to the frame), only faces between min and max size (px).
  std::vector<Detection> detectInWindow(const cv::Mat& gray, cv::Rect window, int min_size_px,
                                        int max_size_px);
  const DetectorConfig& config() const { return config_; }

 private:
  std::vector<Detection> run(const cv::Mat& gray, cv::Rect window, int min_size, int max_size);

  DetectorConfig config_;
  cv::CascadeClassifier cascade_;  // not thread safe: one detector per eye
};

}  // namespace vergence::vision

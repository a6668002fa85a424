// Viola-Jones face detection through OpenCV's CascadeClassifier.
#include "vergence/build_paths.hpp"
#include "vergence/vision/face_detector.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

namespace vergence::vision {

std::string FaceDetector::resolveCascadePath(const std::string& cascade) {
  namespace fs = std::filesystem;
  if (cascade.find('/') != std::string::npos) return cascade;
  if (const char* dir = std::getenv("VERGENCE_CASCADE_DIR"); dir && *dir) {
    const fs::path candidate = fs::path(dir) / cascade;
    if (fs::exists(candidate)) return candidate.string();
  }
  return (fs::path(VERGENCE_CASCADE_DIR) / cascade).string();
}

FaceDetector::FaceDetector(const DetectorConfig& config) : config_(config) {
  const std::string path = resolveCascadePath(config.cascade);
  if (!cascade_.load(path)) {
    throw std::runtime_error("detector.cascade: cannot load '" + path + "'");
  }
}

std::vector<Detection> FaceDetector::detectFull(const cv::Mat& gray) {
  return run(gray, cv::Rect(0, 0, gray.cols, gray.rows), config_.min_size_px, 0);
}

std::vector<Detection> FaceDetector::detectInWindow(const cv::Mat& gray, cv::Rect window,
                                                    int min_size_px, int max_size_px) {
  window &= cv::Rect(0, 0, gray.cols, gray.rows);
  return run(gray, window, std::max(min_size_px, config_.min_size_px), max_size_px);
}

std::vector<Detection> FaceDetector::run(const cv::Mat& gray, cv::Rect window, int min_size,
                                         int max_size) {
  std::vector<Detection> detections;
  if (window.width < min_size || window.height < min_size) return detections;
  std::vector<cv::Rect> boxes;
  std::vector<int> neighbours;
  // Canny pruning only changes old-format Haar cascades; the flag is harmless on the others.
  const int flags = config_.canny_pruning ? cv::CASCADE_DO_CANNY_PRUNING : 0;
  const cv::Size max_box = max_size > 0 ? cv::Size(max_size, max_size) : cv::Size();
  cascade_.detectMultiScale(gray(window), boxes, neighbours, config_.scale_factor,
                            config_.min_neighbors, flags, cv::Size(min_size, min_size), max_box);
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    cv::Rect box = boxes[i];
    box.x += window.x;
    box.y += window.y;
    detections.push_back({box, i < neighbours.size() ? neighbours[i] : 0});
  }
  return detections;
}

}  // namespace vergence::vision

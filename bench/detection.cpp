// Tracking-window face detection against the seed's full-frame call, on the same 640x480
// frames of the simulated head (face at 600 mm, moving a little): mean time each and ratio.
#include "vergence/build_paths.hpp"
#include <chrono>
#include <cstdio>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "vergence/config/config.hpp"
#include "vergence/sim/simulated_rig.hpp"
#include "vergence/vision/face_detector.hpp"
#include "vergence/vision/face_tracker.hpp"

using namespace vergence;

namespace {

double msSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int main() {
  Config config;
  config.sim.realtime = false;
  config.sim.target.motion = SimMotion::Fixed;
  config.sim.face_image = std::string(VERGENCE_TEST_DATA_DIR) + "/astronaut-head.png";
  auto rig = sim::makeSimulatedRig(config);
  std::vector<cv::Mat> frames;
  for (int i = 0; i < 40; ++i) {
    rig->placeTarget({-60.0 + 3 * i, 10.0 - i * 0.5, 600});
    auto frame = rig->cameras().next(1.0);
    if (!frame) return 1;
    cv::Mat gray;
    cv::cvtColor(frame->left.image, gray, cv::COLOR_BGR2GRAY);
    frames.push_back(gray);
  }
  vision::FaceDetector detector(config.detector);
  double full_ms = 0, window_ms = 0;
  int full_found = 0, window_found = 0;
  for (const cv::Mat& gray : frames) {
    auto start = std::chrono::steady_clock::now();
    const auto all = detector.detectFull(gray);
    full_ms += msSince(start);
    if (all.empty()) continue;
    ++full_found;
    // The tracker's window for a face predicted where it was, with a tracking uncertainty.
    const cv::Rect face = all.front().box;
    const vision::FacePrediction p{{face.x + face.width / 2.0 + 2, face.y + face.height / 2.0 - 1},
                                   static_cast<double>(face.width), {3, 3}, 3};
    const cv::Rect window = vision::FaceTracker::windowFor(p, gray.size());
    const auto [low, high] = vision::FaceTracker::sizeRangeFor(p);
    start = std::chrono::steady_clock::now();
    window_found += !detector.detectInWindow(gray, window, low, high).empty();
    window_ms += msSince(start);
  }
  const int n = static_cast<int>(frames.size());
  std::printf("detection on %d frames of 640x480 (face about %d px at 600 mm)\n", n,
              full_found ? static_cast<int>(config.cameras.width / 2 / std::tan(config.cameras.hfov_deg * M_PI / 360) * 150 / 600) : 0);
  std::printf("  full frame (seed's call): %.2f ms per frame, face found in %d\n", full_ms / n, full_found);
  std::printf("  tracking window:          %.2f ms per frame, face found in %d\n",
              window_ms / std::max(1, full_found), window_found);
  std::printf("  ratio full / window: %.1fx (goal >= 10x)\n",
              (full_ms / n) / (window_ms / std::max(1, full_found)));
  return 0;
}

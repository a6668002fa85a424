// Detection per eye while the loop tracks the default random walk (stepped, so the machine's
// load does not enter), against the tracking-window baseline of bench/detection on frames of
// the same run: how often the window finds the face, what a window search and a full-frame
// fallback cost, and the share of time each takes. Then the same loop in real time, where
// rendering, both eyes' searches and the machine's other work share the cores.
#include "vergence/build_paths.hpp"
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <thread>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "vergence/loop/control_loop.hpp"
#include "vergence/sim/simulated_rig.hpp"
#include "vergence/vision/face_detector.hpp"
#include "vergence/vision/face_tracker.hpp"

using namespace vergence;

namespace {

Config defaultWalk(bool realtime) {
  Config config;  // config/default.json: the random walk at 60 mm/s
  config.sim.realtime = realtime;
  config.sim.target.motion = SimMotion::RandomWalk;
  config.sim.target.speed_mm_s = 60;
  config.sim.face_image = std::string(VERGENCE_TEST_DATA_DIR) + "/astronaut-head.png";
  return config;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5))];
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / v.size();
}

struct Samples {
  std::vector<double> tracked, full, width;
  void add(const loop::LoopStatus& s) {
    for (const auto& face : s.faces) {
      if (!face) continue;
      (face->tracked ? tracked : full).push_back(face->detect_ms);
      width.push_back(face->box.width);
    }
  }
  void print(const char* what) const {
    const double n = tracked.size() + full.size();
    std::printf("%s: %zu eye searches with a face; window found it in %.1f %%\n", what,
                static_cast<std::size_t>(n), n > 0 ? 100.0 * tracked.size() / n : 0.0);
    std::printf("  window search per eye: mean %.2f ms, median %.2f, p90 %.2f\n", mean(tracked),
                percentile(tracked, 0.5), percentile(tracked, 0.9));
    std::printf("  full-frame fallback per eye: mean %.2f ms (%zu times)\n", mean(full),
                full.size());
    std::printf("  face width: median %.0f px (10 %% %.0f, 90 %% %.0f)\n", percentile(width, 0.5),
                percentile(width, 0.1), percentile(width, 0.9));
  }
};

// bench/detection's baseline: a window of a still face predicted to 3 px.
double baselineWindowMs(const std::vector<cv::Mat>& frames, const DetectorConfig& detector_config) {
  vision::FaceDetector detector(detector_config);
  std::vector<double> ms;
  for (const cv::Mat& gray : frames) {
    const auto all = detector.detectFull(gray);
    if (all.empty()) continue;
    const cv::Rect face = all.front().box;
    const vision::FacePrediction p{{face.x + face.width / 2.0 + 2, face.y + face.height / 2.0 - 1},
                                   static_cast<double>(face.width), {3, 3}, 3};
    const cv::Rect window = vision::FaceTracker::windowFor(p, gray.size());
    const auto [low, high] = vision::FaceTracker::sizeRangeFor(p);
    const auto start = std::chrono::steady_clock::now();
    detector.detectInWindow(gray, window, low, high);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                     .count());
  }
  return mean(ms);
}

}  // namespace

int main(int argc, char** argv) {
  const int cycles = argc > 1 ? std::atoi(argv[1]) : 600;
  const double seconds = argc > 2 ? std::atof(argv[2]) : 10;
  const Config config = defaultWalk(false);
  auto rig = sim::makeSimulatedRig(config);
  loop::ControlLoop loop(config, *rig, nullptr);
  for (int i = 0; i < 60; ++i) loop.step(1.0);  // acquire first
  Samples stepped;
  std::vector<cv::Mat> frames;
  std::uint64_t last = loop.status().frames_processed;
  for (int i = 0; i < cycles; ++i) {
    loop.step(1.0);
    const auto s = loop.status();
    if (s.frames_processed != last) stepped.add(s);
    last = s.frames_processed;
    if (i % 20 == 0) {
      auto frame = rig->cameras().next(1.0);  // a frame of the same run for the baseline
      if (frame) {
        cv::Mat gray;
        cv::cvtColor(frame->left.image, gray, cv::COLOR_BGR2GRAY);
        frames.push_back(gray);
      }
    }
  }
  const double baseline = baselineWindowMs(frames, config.detector);
  stepped.print("stepped random walk");
  std::printf("  baseline (bench/detection's window, 3 px prediction) on %zu frames of this run: "
              "%.2f ms; window search while tracking / baseline: %.2fx\n",
              frames.size(), baseline, baseline > 0 ? mean(stepped.tracked) / baseline : 0.0);

  const Config rt = defaultWalk(true);
  auto rt_rig = sim::makeSimulatedRig(rt);
  loop::ControlLoop rt_loop(rt, *rt_rig, nullptr);
  rt_loop.start();
  std::this_thread::sleep_for(std::chrono::seconds(2));
  Samples live;
  std::vector<double> both;
  last = rt_loop.status().frames_processed;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    const auto s = rt_loop.status();
    if (s.frames_processed != last) {
      live.add(s);
      both.push_back(s.detect_ms);
    }
    last = s.frames_processed;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  rt_loop.stop();
  live.print("real time random walk");
  std::printf("  both eyes (status detect_ms): median %.2f ms, p90 %.2f; real time / stepped "
              "window search: %.2fx\n",
              percentile(both, 0.5), percentile(both, 0.9),
              mean(stepped.tracked) > 0 ? mean(live.tracked) / mean(stepped.tracked) : 0.0);
  return 0;
}

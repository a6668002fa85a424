// Placing the target: by the simulation, or by a person asked to and confirming.
#include "vergence/experiment/target_placer.hpp"

#include <cmath>
#include <cstdio>

namespace vergence::experiment {

bool SimulatedPlacer::place(const cv::Vec3d& point_mm, std::stop_token stop) {
  if (stop.stop_requested()) return false;
  simulation_.placeTarget(point_mm);
  return true;
}

bool OperatorPlacer::place(const cv::Vec3d& point_mm, std::stop_token stop) {
  std::unique_lock lock(mutex_);
  prompt_ = operatorPrompt(point_mm);
  confirmed_ = false;
  changed_.wait(lock, stop, [&] { return confirmed_; });
  const bool placed = confirmed_;
  prompt_.reset();
  confirmed_ = false;
  return placed;
}

std::optional<std::string> OperatorPlacer::prompt() const {
  std::lock_guard lock(mutex_);
  return prompt_;
}

bool OperatorPlacer::confirm() {
  {
    std::lock_guard lock(mutex_);
    if (!prompt_ || confirmed_) return false;
    confirmed_ = true;
  }
  changed_.notify_all();
  return true;
}

std::string operatorPrompt(const cv::Vec3d& point_mm) {
  char text[160];
  const double cm = point_mm[2] / 10.0;
  const char* format = std::abs(cm - std::round(cm)) < 0.05 ? "%.0f" : "%.1f";
  char distance[32];
  std::snprintf(distance, sizeof distance, format, cm);
  if (std::abs(point_mm[0]) < 0.5 && std::abs(point_mm[1]) < 0.5) {
    std::snprintf(text, sizeof text, "put the face %s cm straight ahead, then press Next",
                  distance);
  } else {
    std::snprintf(
        text, sizeof text,
        "put the face at x %.0f mm, y %.0f mm (down is positive), %s cm ahead, then press Next",
        point_mm[0], point_mm[1], distance);
  }
  return text;
}

}  // namespace vergence::experiment

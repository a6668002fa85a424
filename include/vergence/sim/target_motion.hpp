// Where the simulated target is at any simulated time: fixed, a scripted path (line, circle,
// figure-eight) at a given speed, or a slow smooth random walk in a box in front of the head.
// A pure function of time and seed, so every reader (both eyes, /api/sim) agrees.
#pragma once

#include <mutex>
#include <opencv2/core.hpp>
#include <random>
#include <string>
#include <vector>

#include "vergence/config/config.hpp"
#include "vergence/sim/target_view.hpp"

namespace vergence::sim {

class TargetMotion {
 public:
  // The random walk stays in this box (head frame, mm): in front of the head, within view.
  static constexpr double kWalkHalfWidthMm = 300, kWalkHalfHeightMm = 150;
  static constexpr double kWalkNearMm = 400, kWalkFarMm = 1200;

  // Paths start at `start_time_s`.
  TargetMotion(const SimTargetConfig& config, unsigned seed, double start_time_s = 0);

  cv::Vec3d position(double time_s) const;
  // The position with what the board shows and how it is turned, read together.
  TargetView view(double time_s) const;
  // Holds the target at `position_mm` from now on (motion becomes fixed; what it shows and
  // how it is turned stay).
  void place(const cv::Vec3d& position_mm);
  // A new motion whose path starts at `time_s`.
  void setMotion(const SimTargetConfig& config, double time_s);
  SimTargetConfig config() const;
  static std::string motionName(SimMotion motion);

 private:
  struct Waypoint {
    cv::Vec3d position;
    double time_s;
  };
  cv::Vec3d pathPosition(double elapsed_s) const;
  cv::Vec3d walkPosition(double elapsed_s) const;
  void extendWalkTo(double elapsed_s) const;
  static double figureEightOmega(const SimTargetConfig& config);

  mutable std::mutex mutex_;
  SimTargetConfig config_;
  unsigned seed_;
  double start_time_s_;
  double figure_eight_omega_;           // rad/s, from the path's length and speed
  mutable std::vector<Waypoint> walk_;  // grown lazily; deterministic from the seed
  mutable std::mt19937 walk_rng_;
};

}  // namespace vergence::sim

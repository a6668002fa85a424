// Target paths as functions of simulated time; the random walk is a Catmull-Rom spline through
// seeded waypoints, each a bounded step from the last, so it is smooth and stays in its box.
#include "vergence/sim/target_motion.hpp"

#include <algorithm>
#include <cmath>

namespace vergence::sim {

namespace {

constexpr double kWalkStepMm = 250;   // longest step between waypoints
constexpr double kWalkMarginMm = 30;  // waypoints keep off the walls: the spline may overshoot
constexpr double kMinSegmentS = 0.5;

double unit(std::mt19937& rng) {
  return static_cast<double>(rng()) / 4294967296.0;
}

// Folds a coordinate back into [low, high] as a ball bounces off a wall.
double reflect(double value, double low, double high) {
  const double span = high - low;
  double v = std::fmod(value - low, 2 * span);
  if (v < 0) v += 2 * span;
  return low + (v <= span ? v : 2 * span - v);
}

cv::Vec3d clampToWalkBox(const cv::Vec3d& p, double margin) {
  return {std::clamp(p[0], -TargetMotion::kWalkHalfWidthMm + margin,
                     TargetMotion::kWalkHalfWidthMm - margin),
          std::clamp(p[1], -TargetMotion::kWalkHalfHeightMm + margin,
                     TargetMotion::kWalkHalfHeightMm - margin),
          std::clamp(p[2], TargetMotion::kWalkNearMm + margin, TargetMotion::kWalkFarMm - margin)};
}

// Back and forth over [-1, 1] at unit speed per unit of `s`, starting at 0 going up.
double triangle(double s) {
  const double phase = std::fmod(s + 1.0, 4.0);
  const double p = phase < 0 ? phase + 4.0 : phase;
  return p < 2.0 ? p - 1.0 : 3.0 - p;
}

cv::Vec3d catmullRom(const cv::Vec3d& p0, const cv::Vec3d& p1, const cv::Vec3d& p2,
                     const cv::Vec3d& p3, double t) {
  const double t2 = t * t, t3 = t2 * t;
  return 0.5 * ((2.0 * p1) + (p2 - p0) * t + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * t2 +
                (3.0 * p1 - p0 - 3.0 * p2 + p3) * t3);
}

}  // namespace

TargetMotion::TargetMotion(const SimTargetConfig& config, unsigned seed, double start_time_s)
    : config_(config),
      seed_(seed),
      start_time_s_(start_time_s),
      figure_eight_omega_(figureEightOmega(config)),
      walk_rng_(seed) {}

cv::Vec3d TargetMotion::position(double time_s) const {
  std::lock_guard lock(mutex_);
  return pathPosition(time_s - start_time_s_);
}

TargetView TargetMotion::view(double time_s) const {
  std::lock_guard lock(mutex_);
  return {pathPosition(time_s - start_time_s_), config_.show, config_.orientation_deg};
}

void TargetMotion::place(const cv::Vec3d& position_mm) {
  std::lock_guard lock(mutex_);
  config_.motion = SimMotion::Fixed;
  config_.position_mm = {position_mm[0], position_mm[1], position_mm[2]};
}

void TargetMotion::setMotion(const SimTargetConfig& config, double time_s) {
  std::lock_guard lock(mutex_);
  config_ = config;
  start_time_s_ = time_s;
  figure_eight_omega_ = figureEightOmega(config);
  walk_.clear();
  walk_rng_.seed(seed_);
}

SimTargetConfig TargetMotion::config() const {
  std::lock_guard lock(mutex_);
  return config_;
}

std::string TargetMotion::motionName(SimMotion motion) {
  switch (motion) {
    case SimMotion::Fixed:
      return "fixed";
    case SimMotion::Line:
      return "line";
    case SimMotion::Circle:
      return "circle";
    case SimMotion::FigureEight:
      return "figure_eight";
    case SimMotion::RandomWalk:
      return "random_walk";
  }
  return "?";
}

cv::Vec3d TargetMotion::pathPosition(double elapsed_s) const {
  const cv::Vec3d centre(config_.position_mm[0], config_.position_mm[1], config_.position_mm[2]);
  const double t = std::max(0.0, elapsed_s);
  const double half_width = config_.width_mm / 2.0;
  switch (config_.motion) {
    case SimMotion::Fixed:
      return centre;
    case SimMotion::Line:
      if (half_width <= 0) return centre;
      return centre + cv::Vec3d(half_width * triangle(config_.speed_mm_s * t / half_width), 0, 0);
    case SimMotion::Circle: {
      if (half_width <= 0) return centre;
      const double angle = config_.speed_mm_s * t / half_width;
      return centre + cv::Vec3d(half_width * std::cos(angle), half_width * std::sin(angle), 0);
    }
    case SimMotion::FigureEight: {
      const double angle = figure_eight_omega_ * t;
      return centre + cv::Vec3d(half_width * std::sin(angle),
                                config_.height_mm / 2.0 * std::sin(2.0 * angle), 0);
    }
    case SimMotion::RandomWalk:
      return walkPosition(t);
  }
  return centre;
}

// The angular rate that makes the figure-eight's mean speed the configured one.
double TargetMotion::figureEightOmega(const SimTargetConfig& config) {
  constexpr int kSteps = 720;
  const double a = config.width_mm / 2.0, b = config.height_mm / 2.0;
  double length = 0;
  for (int i = 0; i < kSteps; ++i) {
    const double u = 2 * M_PI * (i + 0.5) / kSteps;
    length += std::hypot(a * std::cos(u), 2 * b * std::cos(2 * u)) * (2 * M_PI / kSteps);
  }
  return length > 0 ? 2 * M_PI * config.speed_mm_s / length : 0;
}

cv::Vec3d TargetMotion::walkPosition(double elapsed_s) const {
  if (config_.speed_mm_s <= 0) {
    return clampToWalkBox({config_.position_mm[0], config_.position_mm[1], config_.position_mm[2]},
                          0);
  }
  extendWalkTo(elapsed_s);
  const auto after = std::upper_bound(walk_.begin(), walk_.end(), elapsed_s,
                                      [](double t, const Waypoint& w) { return t < w.time_s; });
  const std::size_t k = static_cast<std::size_t>(after - walk_.begin()) - 1;  // segment k..k+1
  const auto at = [&](std::size_t i) { return walk_[std::min(i, walk_.size() - 1)].position; };
  const cv::Vec3d before = k == 0 ? at(0) : at(k - 1);  // at rest at the start
  const double span = walk_[k + 1].time_s - walk_[k].time_s;
  const double u = std::clamp((elapsed_s - walk_[k].time_s) / span, 0.0, 1.0);
  return clampToWalkBox(catmullRom(before, at(k), at(k + 1), at(k + 2), u), 0);
}

void TargetMotion::extendWalkTo(double elapsed_s) const {
  if (walk_.empty()) {
    const cv::Vec3d start(config_.position_mm[0], config_.position_mm[1], config_.position_mm[2]);
    walk_.push_back({clampToWalkBox(start, kWalkMarginMm), 0.0});
  }
  // Two waypoints beyond the segment asked for, as the spline needs them.
  while (walk_.size() < 3 || walk_[walk_.size() - 2].time_s <= elapsed_s) {
    cv::Vec3d direction;
    do {
      direction = {2 * unit(walk_rng_) - 1, 2 * unit(walk_rng_) - 1, 2 * unit(walk_rng_) - 1};
    } while (cv::norm(direction) > 1.0 || cv::norm(direction) < 0.1);
    const double length = kWalkStepMm * (0.5 + 0.5 * unit(walk_rng_));
    const cv::Vec3d& last = walk_.back().position;
    const cv::Vec3d raw = last + direction * (length / cv::norm(direction));
    const double m = kWalkMarginMm;
    const cv::Vec3d next(reflect(raw[0], -kWalkHalfWidthMm + m, kWalkHalfWidthMm - m),
                         reflect(raw[1], -kWalkHalfHeightMm + m, kWalkHalfHeightMm - m),
                         reflect(raw[2], kWalkNearMm + m, kWalkFarMm - m));
    const double duration = std::max(kMinSegmentS, cv::norm(next - last) / config_.speed_mm_s);
    walk_.push_back({next, walk_.back().time_s + duration});
  }
}

}  // namespace vergence::sim

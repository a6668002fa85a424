// A constant-velocity Kalman filter on the triangulated face point (base frame, mm): position
// and velocity from measurements that each carry their own covariance (a frame taken while
// the head moved is less certain than one taken at rest), extrapolated to any time so that a
// command can aim at where the face will be when the servos get there.
#pragma once

#include <optional>

#include <opencv2/core.hpp>

namespace vergence::control {

class TargetFilter {
 public:
  // White-noise acceleration of the face (mm/s^2, one sigma): a person's head, or the
  // simulator's figure-eight at 300 mm/s (about 1.5 m/s^2 at its tightest).
  static constexpr double kDefaultAccelSigma = 1500.0;
  // Consecutive measurements that disagree with the track before it starts afresh.
  static constexpr int kRejectsBeforeRestart = 3;

  explicit TargetFilter(double accel_sigma_mm_s2 = kDefaultAccelSigma);

  void reset();
  bool initialised() const { return initialised_; }
  // A measurement of the face point at `time_s` with covariance `covariance` (mm^2). False when
  // it was rejected as inconsistent with the track (a wrong face, a wild triangulation).
  bool update(double time_s, const cv::Vec3d& point_mm, const cv::Matx33d& covariance);

  double time() const { return time_s_; }
  cv::Vec3d position() const { return {x_(0), x_(1), x_(2)}; }
  cv::Vec3d velocity() const { return {x_(3), x_(4), x_(5)}; }
  // Extrapolated to `time_s` (constant velocity), with its covariance.
  cv::Vec3d positionAt(double time_s) const;
  cv::Matx33d positionCovarianceAt(double time_s) const;
  cv::Matx33d velocityCovariance() const;
  // How sure the filter is that the face moves at all: speed over its one-sigma (0 when unsure).
  double speedSignificance() const;

  // The covariance of a triangulated point seen from the head's origin: `lateral_sigma_mm`
  // across the line of sight, `depth_sigma_mm` along it.
  static cv::Matx33d pointCovariance(const cv::Vec3d& point_mm, double lateral_sigma_mm,
                                     double depth_sigma_mm);

 private:
  using Vec6 = cv::Vec<double, 6>;
  using Mat6 = cv::Matx<double, 6, 6>;
  void predictTo(double time_s);
  Mat6 transition(double dt) const;
  Mat6 processNoise(double dt) const;

  double accel_sigma_;
  bool initialised_ = false;
  int rejects_ = 0;
  double time_s_ = 0;
  Vec6 x_;
  Mat6 p_;
};

}  // namespace vergence::control

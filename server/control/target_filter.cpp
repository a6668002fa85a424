// The face point's constant-velocity Kalman filter.
#include "vergence/control/target_filter.hpp"

#include <algorithm>
#include <cmath>

namespace vergence::control {

namespace {
// A new track knows nothing of the face's speed: a brisk walk either way.
constexpr double kInitialSpeedSigma = 500.0;  // mm/s
// Mahalanobis distance squared beyond which a measurement is an outlier (3 dof, 99.9 %).
constexpr double kGate = 16.3;
}  // namespace

TargetFilter::TargetFilter(double accel_sigma_mm_s2) : accel_sigma_(accel_sigma_mm_s2) {}

void TargetFilter::reset() {
  initialised_ = false;
  rejects_ = 0;
}

TargetFilter::Mat6 TargetFilter::transition(double dt) const {
  Mat6 f = Mat6::eye();
  for (int i = 0; i < 3; ++i) f(i, i + 3) = dt;
  return f;
}

TargetFilter::Mat6 TargetFilter::processNoise(double dt) const {
  // White acceleration integrated over the interval (the continuous model's x: dt^3/3,
  // xv: dt^2/2, v: dt), its density set so that the velocity changes by the acceleration's
  // sigma times dt over it (a bounded acceleration, not a random walk's sqrt(dt)). One constant
  // acceleration per interval (x: dt^4/4, xv: dt^3/2, v: dt^2) is the same at the frame period
  // but ties velocity to position completely: after a gap between measurements (a camera
  // whose frames are measured only at rest, 0.17 s apart) one position fixed the velocity at
  // twice the mean speed over the gap with no uncertainty left, the next, truthful, frame was
  // rejected as an outlier, and the aim ran 100 mm ahead of the face.
  const double q = accel_sigma_ * accel_sigma_ * dt;
  const double dt2 = dt * dt, dt3 = dt2 * dt;
  Mat6 n = Mat6::zeros();
  for (int i = 0; i < 3; ++i) {
    n(i, i) = q * dt3 / 3;
    n(i, i + 3) = n(i + 3, i) = q * dt2 / 2;
    n(i + 3, i + 3) = q * dt;
  }
  return n;
}

void TargetFilter::predictTo(double time_s) {
  const double dt = time_s - time_s_;
  if (dt <= 0) return;  // an older measurement is taken as of now
  const Mat6 f = transition(dt);
  x_ = f * x_;
  p_ = f * p_ * f.t() + processNoise(dt);
  time_s_ = time_s;
}

bool TargetFilter::update(double time_s, const cv::Vec3d& z, const cv::Matx33d& r) {
  if (!initialised_) {
    x_ = Vec6(z[0], z[1], z[2], 0, 0, 0);
    p_ = Mat6::zeros();
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) p_(i, j) = r(i, j);
      p_(i + 3, i + 3) = kInitialSpeedSigma * kInitialSpeedSigma;
    }
    time_s_ = time_s;
    initialised_ = true;
    rejects_ = 0;
    return true;
  }
  predictTo(time_s);
  const cv::Vec3d y = z - position();
  cv::Matx33d s = r;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) s(i, j) += p_(i, j);
  }
  const cv::Matx33d s_inv = s.inv(cv::DECOMP_CHOLESKY);
  const double distance2 = (y.t() * s_inv * y)(0);
  if (!std::isfinite(distance2) || distance2 > kGate) {
    // A face far from the track: a wrong one once or twice, a new track when it persists.
    if (++rejects_ >= kRejectsBeforeRestart) {
      initialised_ = false;
      return update(time_s, z, r);
    }
    return false;
  }
  rejects_ = 0;
  cv::Matx<double, 6, 3> ph;  // P H^T: the first three columns of P
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 3; ++j) ph(i, j) = p_(i, j);
  }
  const cv::Matx<double, 6, 3> k = ph * s_inv;
  x_ += k * y;
  // Joseph-free form is fine here: K S K^T keeps P symmetric when applied as P - K S K^T.
  p_ -= k * s * k.t();
  for (int i = 0; i < 6; ++i) {
    for (int j = i + 1; j < 6; ++j) p_(i, j) = p_(j, i) = 0.5 * (p_(i, j) + p_(j, i));
  }
  return true;
}

cv::Vec3d TargetFilter::positionAt(double time_s) const {
  const double dt = time_s - time_s_;
  return position() + velocity() * dt;
}

cv::Matx33d TargetFilter::positionCovarianceAt(double time_s) const {
  const double dt = std::max(0.0, time_s - time_s_);
  const Mat6 p = transition(dt) * p_ * transition(dt).t() + processNoise(dt);
  return p.get_minor<3, 3>(0, 0);
}

cv::Matx33d TargetFilter::velocityCovariance() const { return p_.get_minor<3, 3>(3, 3); }

double TargetFilter::speedSignificance() const {
  if (!initialised_) return 0;
  const cv::Vec3d v = velocity();
  const double speed = cv::norm(v);
  if (speed <= 0) return 0;
  const cv::Vec3d u = v / speed;
  const double var = (u.t() * velocityCovariance() * u)(0);
  return var > 0 ? speed / std::sqrt(var) : 0;
}

cv::Matx33d TargetFilter::pointCovariance(const cv::Vec3d& point_mm, double lateral_sigma_mm,
                                          double depth_sigma_mm) {
  const double n = cv::norm(point_mm);
  const cv::Vec3d d = n > 0 ? point_mm / n : cv::Vec3d(0, 0, 1);
  const double lat2 = lateral_sigma_mm * lateral_sigma_mm;
  const double dep2 = depth_sigma_mm * depth_sigma_mm;
  return lat2 * cv::Matx33d::eye() + (dep2 - lat2) * (d * d.t());
}

}  // namespace vergence::control

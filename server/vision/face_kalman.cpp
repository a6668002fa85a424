// Constant-velocity Kalman filter on a face's centre and size.
#include "vergence/vision/face_kalman.hpp"

#include <cmath>

namespace vergence::vision {

void FaceKalman::initialise(cv::Point2d centre, double size, double time_s) {
  x_ = Vec6(centre.x, centre.y, size, 0, 0, 0);
  p_ = Mat6::zeros();
  const double m = params_.measurement_sigma_px, s = params_.size_measurement_sigma_px;
  const double v = params_.initial_velocity_sigma_px_s;
  p_(0, 0) = p_(1, 1) = m * m;
  p_(2, 2) = s * s;
  p_(3, 3) = p_(4, 4) = v * v;
  p_(5, 5) = (v / 4) * (v / 4);
  time_s_ = time_s;
  initialised_ = true;
}

void FaceKalman::predictTo(double time_s) {
  const double dt = time_s - time_s_;
  if (!initialised_ || dt <= 0) return;
  Mat6 f = Mat6::eye();
  for (int i = 0; i < 3; ++i) f(i, i + 3) = dt;
  // White acceleration noise, per axis: q * [dt^4/4, dt^3/2; dt^3/2, dt^2].
  Mat6 q = Mat6::zeros();
  for (int i = 0; i < 3; ++i) {
    const double a = i < 2 ? params_.accel_sigma_px_s2 : params_.size_accel_sigma_px_s2;
    const double qa = a * a;
    q(i, i) = qa * std::pow(dt, 4) / 4;
    q(i, i + 3) = q(i + 3, i) = qa * std::pow(dt, 3) / 2;
    q(i + 3, i + 3) = qa * dt * dt;
  }
  x_ = f * x_;
  p_ = f * p_ * f.t() + q;
  time_s_ = time_s;
}

void FaceKalman::correctAxis(int axis, double value, double sigma) {
  // Scalar updates in turn: the measurement noise is diagonal, so this equals the joint update.
  const double innovation = value - x_(axis);
  const double s = p_(axis, axis) + sigma * sigma;
  Vec6 k;
  for (int i = 0; i < 6; ++i) k(i) = p_(i, axis) / s;
  x_ += k * innovation;
  Mat6 updated = p_;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) updated(i, j) -= k(i) * p_(axis, j);
  p_ = updated;
}

void FaceKalman::correct(cv::Point2d centre, double size) {
  if (!initialised_) return;
  correctAxis(0, centre.x, params_.measurement_sigma_px);
  correctAxis(1, centre.y, params_.measurement_sigma_px);
  correctAxis(2, size, params_.size_measurement_sigma_px);
}

void FaceKalman::shift(cv::Point2d delta_px, double sigma_px) {
  if (!initialised_) return;
  x_(0) += delta_px.x;
  x_(1) += delta_px.y;
  p_(0, 0) += sigma_px * sigma_px;
  p_(1, 1) += sigma_px * sigma_px;
}

cv::Point2d FaceKalman::centreSigma() const {
  return {std::sqrt(p_(0, 0)), std::sqrt(p_(1, 1))};
}

double FaceKalman::sizeSigma() const { return std::sqrt(p_(2, 2)); }

}  // namespace vergence::vision

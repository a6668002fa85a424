// Constant-velocity Kalman filter on a face's image centre and size, with variable time steps
// and a shift for the image motion the head's own moves cause.
#pragma once

#include <opencv2/core.hpp>

namespace vergence::vision {

struct FaceKalmanParams {
  double accel_sigma_px_s2 = 600;  // how hard a face may change speed in the image
  double size_accel_sigma_px_s2 = 150;
  double measurement_sigma_px = 2.0;
  double size_measurement_sigma_px = 4.0;
  double initial_velocity_sigma_px_s = 200;
};

class FaceKalman {
 public:
  explicit FaceKalman(const FaceKalmanParams& params = {}) : params_(params) {}

  void initialise(cv::Point2d centre, double size, double time_s);
  bool initialised() const { return initialised_; }
  // Moves the state to `time_s` (an earlier time is ignored).
  void predictTo(double time_s);
  void correct(cv::Point2d centre, double size);
  // The head turned: everything in the image moved by `delta_px`, known to within `sigma_px`.
  void shift(cv::Point2d delta_px, double sigma_px);

  cv::Point2d centre() const { return {x_(0), x_(1)}; }
  double size() const { return x_(2); }
  cv::Point2d velocity() const { return {x_(3), x_(4)}; }
  cv::Point2d centreSigma() const;
  double sizeSigma() const;

 private:
  using Vec6 = cv::Vec<double, 6>;
  using Mat6 = cv::Matx<double, 6, 6>;
  void correctAxis(int axis, double value, double sigma);

  FaceKalmanParams params_;
  bool initialised_ = false;
  double time_s_ = 0;
  Vec6 x_;   // cx, cy, size, vx, vy, vsize
  Mat6 p_;
};

}  // namespace vergence::vision

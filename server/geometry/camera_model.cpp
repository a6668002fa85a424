// Pinhole camera model from the FoV or a calibration.
#include "vergence/geometry/camera_model.hpp"

#include <cmath>

#include <opencv2/calib3d.hpp>

namespace vergence::geometry {

CameraModel CameraModel::fromFov(int width, int height, double hfov_deg) {
  CameraModel m;
  m.width_ = width;
  m.height_ = height;
  m.fx_ = m.fy_ = (width / 2.0) / std::tan(hfov_deg * M_PI / 360.0);
  // Continuous image coordinates with pixel i spanning [i, i+1): the centre is w/2, and a
  // detector box's centre x + w/2 is in the same convention.
  m.cx_ = width / 2.0;
  m.cy_ = height / 2.0;
  return m;
}

CameraModel CameraModel::fromCalibration(int width, int height, const CameraCalibration& c) {
  CameraModel m;
  m.width_ = width;
  m.height_ = height;
  m.fx_ = c.fx;
  m.fy_ = c.fy;
  m.cx_ = c.cx;
  m.cy_ = c.cy;
  m.distortion_ = c.distortion;
  return m;
}

cv::Vec3d CameraModel::pixelToRay(cv::Point2d pixel) const {
  if (distortion_.empty()) {
    return {(pixel.x - cx_) / fx_, (pixel.y - cy_) / fy_, 1.0};
  }
  const cv::Matx33d k(fx_, 0, cx_, 0, fy_, cy_, 0, 0, 1);
  std::vector<cv::Point2d> in{pixel}, out;
  // The default five iterations leave pixels of error near the corners of a wide lens.
  cv::undistortPoints(in, out, k, distortion_, cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 200, 1e-12));
  return {out[0].x, out[0].y, 1.0};
}

std::optional<cv::Point2d> CameraModel::project(const cv::Vec3d& p) const {
  if (p[2] <= 1e-9) return std::nullopt;
  double x = p[0] / p[2], y = p[1] / p[2];
  if (!distortion_.empty()) {
    // OpenCV's radial-tangential model, k1 k2 p1 p2 [k3]; rational terms ignored.
    const auto d = [&](size_t i) { return i < distortion_.size() ? distortion_[i] : 0.0; };
    const double r2 = x * x + y * y;
    const double radial = 1 + d(0) * r2 + d(1) * r2 * r2 + d(4) * r2 * r2 * r2;
    const double xd = x * radial + 2 * d(2) * x * y + d(3) * (r2 + 2 * x * x);
    const double yd = y * radial + d(2) * (r2 + 2 * y * y) + 2 * d(3) * x * y;
    x = xd;
    y = yd;
  }
  return cv::Point2d{fx_ * x + cx_, fy_ * y + cy_};
}

double CameraModel::horizontalAngle(cv::Point2d pixel) const {
  const cv::Vec3d ray = pixelToRay(pixel);
  return std::atan2(ray[0], ray[2]);
}

double CameraModel::verticalAngle(cv::Point2d pixel) const {
  const cv::Vec3d ray = pixelToRay(pixel);
  return std::atan2(ray[1], std::hypot(ray[0], ray[2]));
}

double CameraModel::hfovDeg() const { return 2.0 * std::atan(width_ / 2.0 / fx_) * 180.0 / M_PI; }

}  // namespace vergence::geometry

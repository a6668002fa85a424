// Pinhole camera: intrinsics from the horizontal FoV (contract) or from a calibration,
// pixel <-> ray direction in the camera frame (x right, y down, z forward).
//
// Image coordinates are continuous with pixel i spanning [i, i+1): the principal point of an
// uncalibrated 640x480 camera is (320, 240), and a detector box {x, y, w, h} has its centre at
// (x + w/2, y + h/2) in the same convention. OpenCV's warp functions put pixel centres at
// integers, so a renderer maps a model coordinate u to OpenCV's u - 0.5.
#pragma once

#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "vergence/config/config.hpp"

namespace vergence::geometry {

class CameraModel {
 public:
  // fx = fy = (width/2) / tan(hfov/2), principal point at the image centre.
  static CameraModel fromFov(int width, int height, double hfov_deg);
  static CameraModel fromCalibration(int width, int height, const CameraCalibration& calibration);

  // Unit-free ray direction (z = 1) through a pixel, undistorted when a calibration has distortion.
  cv::Vec3d pixelToRay(cv::Point2d pixel) const;
  // Projection of a point in the camera frame; nullopt behind the camera (z <= 0).
  std::optional<cv::Point2d> project(const cv::Vec3d& point_camera) const;
  // Horizontal angle (radians, positive to the camera's right) from the optical axis to the
  // pixel's ray: the geometric vergence correction. Vertical likewise (positive down).
  double horizontalAngle(cv::Point2d pixel) const;
  double verticalAngle(cv::Point2d pixel) const;

  double fx() const { return fx_; }
  double fy() const { return fy_; }
  double cx() const { return cx_; }
  double cy() const { return cy_; }
  int width() const { return width_; }
  int height() const { return height_; }
  double hfovDeg() const;
  cv::Point2d centre() const { return {cx_, cy_}; }
  const std::vector<double>& distortion() const { return distortion_; }

 private:
  int width_ = 0, height_ = 0;
  double fx_ = 1, fy_ = 1, cx_ = 0, cy_ = 0;
  std::vector<double> distortion_;
};

}  // namespace vergence::geometry

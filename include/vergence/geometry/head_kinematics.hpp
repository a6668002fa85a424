// Forward and inverse kinematics of the head in the contract's frame: origin at the baseline's
// midpoint (pan = tilt = 0), x right, y down, z forward, millimetres, angles in degrees.
// Pan about y (positive to the head's right), then tilt about the panned x (positive up);
// each eye at x = -b/2 (left) / +b/2 (right) turns about its own vertical axis, positive inward.
// A real camera's optical centre usually sits ahead of its servo's axis (by a distance measured
// with a ruler): it then lies on the optical axis, `optical_centre_ahead_mm` from the axis.
#pragma once

#include <optional>

#include <opencv2/core.hpp>

namespace vergence::geometry {

struct HeadAngles {
  double pan_deg = 0, tilt_deg = 0, left_deg = 0, right_deg = 0;
};

enum class Eye { Left = 0, Right = 1 };

// A rigid pose: world = rotation * local + position. The camera frame is OpenCV's.
struct Pose {
  cv::Matx33d rotation = cv::Matx33d::eye();
  cv::Vec3d position{0, 0, 0};
  cv::Vec3d toLocal(const cv::Vec3d& world) const { return rotation.t() * (world - position); }
  cv::Vec3d toWorld(const cv::Vec3d& local) const { return rotation * local + position; }
};

cv::Matx33d rotationAboutY(double angle_rad);
cv::Matx33d rotationAboutX(double angle_rad);

class HeadKinematics {
 public:
  explicit HeadKinematics(double baseline_mm, double optical_centre_ahead_mm = 0)
      : baseline_mm_(baseline_mm), ahead_mm_(optical_centre_ahead_mm) {}
  double baselineMm() const { return baseline_mm_; }
  double opticalCentreAheadMm() const { return ahead_mm_; }

  // The head frame (pan and tilt applied, vergence not) in the base frame.
  Pose headPose(const HeadAngles& angles) const;
  // The camera frame of one eye in the base frame.
  Pose eyePose(const HeadAngles& angles, Eye eye) const;

  // Fixate a point with symmetric vergence: pan centres it, tilt levels it. nullopt when the
  // point is at the origin or behind the baseline plane after panning.
  std::optional<HeadAngles> lookAt(const cv::Vec3d& point_mm) const;
  // Vergence only: the eye angles that fixate a point with pan and tilt kept as given.
  // Vertical error is left to tilt. nullopt for a point at or behind an eye.
  std::optional<HeadAngles> vergeOn(const cv::Vec3d& point_mm, double pan_deg, double tilt_deg) const;
  // The point on one eye's ray through `pixel` whose depth (contract: along the head's
  // forward axis from the baseline) is depth_mm; nullopt when the ray never gets there.
  std::optional<cv::Vec3d> pointOnRayAtDepth(const HeadAngles& angles, Eye eye,
                                             const cv::Vec3d& ray_camera, double depth_mm) const;
  // The contract's depth_mm of a point: its z in the (panned, tilted) head frame.
  double depthOf(const HeadAngles& angles, const cv::Vec3d& point_mm) const;

 private:
  double baseline_mm_;
  double ahead_mm_;
};

}  // namespace vergence::geometry

// Depth of the face, two ways: the seed's Algorithm 4 from the commanded vergence angles, and
// the closest approach of both eyes' rays through the face centres, which includes the
// residual disparity the eyes have not verged away (measured below a pixel when refined).
#pragma once

#include <array>
#include <optional>

#include <opencv2/core.hpp>

#include "vergence/control/control_context.hpp"
#include "vergence/geometry/head_kinematics.hpp"
#include "vergence/vision/stereo_face_finder.hpp"

namespace vergence::control {

struct DepthReading {
  double depth_mm = 0;      // contract's depth of the face point
  double sigma_mm = 0;      // one sigma: jitter, servo quantisation and calibration together
  double calibration_sigma_mm = 0;  // the calibration's own share (0 when uncalibrated)
  cv::Vec3d point_mm;       // the face point, base frame
  double ray_gap_mm = 0;
  std::optional<double> seed_depth_mm;  // Algorithm 4 from the angles alone
  bool refined = false;     // the disparity came from the sub-pixel patch match
};

// Disparity jitter assumed per eye: the patch match's, or the detector box's.
inline constexpr double kRefinedSigmaPx = 0.1;
inline constexpr double kBoxSigmaPx = 1.0;

// Covariance of (left offset deg, left scale, right offset deg, right scale), row-major, as the
// known-distance fit leaves it (geometry::HeadCalibration::vergence_covariance).
using VergenceCovariance = std::array<double, 16>;

std::optional<DepthReading> estimateDepth(const ControlContext& context,
                                          const geometry::HeadAngles& angles,
                                          const vision::StereoFaces& faces,
                                          const std::optional<VergenceCovariance>& calibration = {});

// One sigma of a depth from the calibration's uncertainty alone: each eye's physical angle is
// scale * nominal + offset, so an offset error moves it one for one and a scale error by the
// nominal angle; the depth's slope against each eye's angle is taken by re-triangulating.
double calibrationDepthSigmaMm(const ControlContext& context, const geometry::HeadAngles& angles,
                               const cv::Vec3d& left_ray, const cv::Vec3d& right_ray,
                               const VergenceCovariance& covariance);

// One sigma of a depth from the joints' angles being known only to `sigma_deg` (pan, tilt, left,
// right; a frame taken while the horns moved): each joint's share by re-triangulating with it
// moved by its sigma, the shares independent. 0 when every sigma is 0; nullopt when a moved
// joint's rays no longer meet.
std::optional<double> poseDepthSigmaMm(const ControlContext& context,
                                       const geometry::HeadAngles& angles,
                                       const vision::StereoFaces& faces,
                                       const std::array<double, 4>& sigma_deg);

}  // namespace vergence::control

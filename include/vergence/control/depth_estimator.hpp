// Depth of the face, two ways: the seed's Algorithm 4 from the commanded vergence angles, and
// the closest approach of both eyes' rays through the face centres, which includes the
// residual disparity the eyes have not verged away (measured below a pixel when refined).
#pragma once

#include <optional>

#include <opencv2/core.hpp>

#include "vergence/control/control_context.hpp"
#include "vergence/geometry/head_kinematics.hpp"
#include "vergence/vision/stereo_face_finder.hpp"

namespace vergence::control {

struct DepthReading {
  double depth_mm = 0;      // contract's depth of the face point
  double sigma_mm = 0;      // one sigma from disparity jitter and servo quantisation
  cv::Vec3d point_mm;       // the face point, base frame
  double ray_gap_mm = 0;
  std::optional<double> seed_depth_mm;  // Algorithm 4 from the angles alone
  bool refined = false;     // the disparity came from the sub-pixel patch match
};

// Disparity jitter assumed per eye: the patch match's, or the detector box's.
inline constexpr double kRefinedSigmaPx = 0.1;
inline constexpr double kBoxSigmaPx = 1.0;

std::optional<DepthReading> estimateDepth(const ControlContext& context,
                                          const geometry::HeadAngles& angles,
                                          const vision::StereoFaces& faces);

}  // namespace vergence::control

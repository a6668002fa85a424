// Depth and fixation point, two ways: the seed's Algorithm 4 from the vergence angles, and the
// meeting of the two eye rays through the detected face pixels.
#pragma once

#include <optional>

#include <opencv2/core.hpp>

#include "vergence/geometry/head_kinematics.hpp"

namespace vergence::geometry {

// Algorithm 4 as the seed wrote it: with thetaL' = 90 - left and thetaR' = 90 - right,
// depth = b * tan(L') tan(R') / (tan(L') + tan(R')), i.e. b / (tan(left) + tan(right)).
// Signed angles (the seed's were unsigned); nullopt when the eyes are parallel or diverge.
std::optional<double> seedDepthFromVergence(double baseline_mm, double left_deg, double right_deg);

struct Triangulation {
  cv::Vec3d point_mm;    // where the rays cross in the head's horizontal plane, midway between
                         // their heights there; base frame
  double depth_mm;       // contract's depth: z in the head frame
  double ray_gap_mm;     // how far apart the rays pass there (a vertical disparity)
};

// Where two eye rays meet, judged in the head's horizontal plane (the eyes turn about its
// vertical axis, so a vertical disparity no joint removes does not move the depth); nullopt
// when they are (nearly) parallel there or meet behind either eye.
std::optional<Triangulation> triangulateRays(const HeadKinematics& head, const HeadAngles& angles,
                                             const cv::Vec3d& left_ray_camera,
                                             const cv::Vec3d& right_ray_camera);

// The fixation point of the optical axes themselves (the rays through both image centres).
std::optional<Triangulation> fixationPoint(const HeadKinematics& head, const HeadAngles& angles);

}  // namespace vergence::geometry

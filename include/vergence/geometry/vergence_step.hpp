// The geometric vergence step (the seed's Algorithm 2, done right): each eye's full correction
// angle from the face's pixel offset through the camera model, signed in the contract's sense.
#pragma once

#include <opencv2/core.hpp>

#include "vergence/geometry/camera_model.hpp"
#include "vergence/geometry/head_kinematics.hpp"

namespace vergence::geometry {

// The change of the eye's joint angle (degrees) that puts `pixel` on the optical axis
// horizontally. A face right of centre turns the left eye inward (+) and the right eye
// outward (-), since both must turn toward the head's right.
double vergenceCorrectionDeg(const CameraModel& camera, Eye eye, cv::Point2d pixel);

// The seed's depth-scaled form: atan(depth * tan(FoV/2) * (offset / halfWidth) / depth),
// magnitude only. Kept to show (and test) that depth cancels and it equals the above for an
// ideal FoV camera.
double seedGeometricMagnitudeDeg(double previous_depth_mm, double fov_deg, double offset_px,
                                 double half_width_px);

}  // namespace vergence::geometry

// View directions from the modelled horn positions.
#include "vergence/loop/view_motion.hpp"

#include "vergence/geometry/joint_mapping.hpp"

namespace vergence::loop {

cv::Point2d viewDirectionDeg(int eye, double time_s, const control::SettleModel& settle,
                             const ServosConfig& servos) {
  const auto angle = [&](Joint joint) {
    return geometry::positionToAngle(servos.joint(joint), settle.positionAt(joint, time_s));
  };
  const double pan = angle(Joint::Pan);
  const double across = eye == 0 ? pan + angle(Joint::Left) : pan - angle(Joint::Right);
  return {across, angle(Joint::Tilt)};
}

cv::Point2d contentShiftPx(cv::Point2d deg, double fx) {
  return {-fx * deg.x * CV_PI / 180.0, fx * deg.y * CV_PI / 180.0};
}

cv::Point2d modelledViewShiftPx(int eye, double from_s, double to_s,
                                const control::SettleModel& settle, const ServosConfig& servos,
                                double fx) {
  return contentShiftPx(viewDirectionDeg(eye, to_s, settle, servos) -
                            viewDirectionDeg(eye, from_s, settle, servos),
                        fx);
}

}  // namespace vergence::loop

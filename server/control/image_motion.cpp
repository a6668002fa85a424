// The image motion caused by the head's own moves.
#include "vergence/control/image_motion.hpp"

namespace vergence::control {

std::optional<cv::Point2d> imageShift(const ControlContext& context, geometry::Eye eye,
                                      cv::Point2d pixel, double depth_mm,
                                      const geometry::HeadAngles& from,
                                      const geometry::HeadAngles& to) {
  const auto point =
      context.head.pointOnRayAtDepth(from, eye, context.camera(eye).pixelToRay(pixel), depth_mm);
  if (!point) return std::nullopt;
  const auto moved = context.camera(eye).project(context.head.eyePose(to, eye).toLocal(*point));
  if (!moved) return std::nullopt;
  return *moved - pixel;
}

}  // namespace vergence::control

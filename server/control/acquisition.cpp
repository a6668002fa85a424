// Acquisition: ray search from one eye, sweep when neither sees the face.
#include "vergence/control/acquisition.hpp"

#include <algorithm>
#include <cmath>

#include "vergence/control/aim.hpp"

namespace vergence::control {

Acquisition::Acquisition(const ControlContext& context) : context_(context) {}

void Acquisition::found() {
  missing_frames_ = 0;
  one_eye_frames_ = 0;
  ray_try_ = 0;
  sweep_index_ = 0;
}

void Acquisition::reset() { found(); }

std::vector<SweepPose> Acquisition::sweepPattern() {
  // Depths from far to near (near faces fall out of both views first), straight ahead first,
  // then to either side.
  std::vector<SweepPose> poses;
  for (double pan : {0.0, -25.0, 25.0}) {
    for (double depth : {900.0, 450.0, 280.0, 200.0, 150.0}) poses.push_back({pan, depth});
  }
  return poses;
}

std::vector<double> Acquisition::rayDepths(geometry::Eye eye, const vision::FaceMeasurement& face,
                                           std::optional<double> current_depth) const {
  const double width = std::max(1.0, face.box.width);
  const double by_size = context_.camera(eye).fx() * kFaceWidthMm / width;
  std::vector<double> depths{by_size};
  if (context_.control.initial_depth_mm > 0) depths.push_back(context_.control.initial_depth_mm);
  if (current_depth) depths.push_back(*current_depth);
  for (double factor : {0.75, 1.35, 0.55, 1.8}) depths.push_back(by_size * factor);
  return depths;
}

std::optional<ControlCommand> Acquisition::searchAlongRay(geometry::Eye eye,
                                                          const vision::FaceMeasurement& face,
                                                          const HeadState& head) {
  const std::vector<double> depths = rayDepths(eye, face, head.depth_mm);
  const cv::Vec3d ray = context_.camera(eye).pixelToRay(face.centre);
  for (std::size_t tries = 0; tries < depths.size(); ++tries) {
    const double depth = depths[ray_try_++ % depths.size()];
    const auto point = context_.head.pointOnRayAtDepth(head.exposure_angles, eye, ray, depth);
    if (!point) continue;
    const auto angles = aimAt(context_, *point, head.exposure_angles);
    if (!angles) continue;
    ControlCommand command;
    command.angles = *angles;
    command.reason = "ray search";
    return command;
  }
  return std::nullopt;
}

std::optional<ControlCommand> Acquisition::sweep(const HeadState& head) {
  const std::vector<SweepPose> poses = sweepPattern();
  const SweepPose pose = poses[sweep_index_++ % poses.size()];
  const auto angles =
      aimAt(context_, pointAhead(context_, pose.pan_deg, 0.0, pose.depth_mm), head.angles);
  if (!angles) return std::nullopt;
  ControlCommand command;
  command.angles = *angles;
  command.reason = "sweep";
  return command;
}

std::optional<ControlCommand> Acquisition::update(const vision::StereoFaces& faces,
                                                  const HeadState& head) {
  // A search's step is taken from a frame at rest: mid-move the frame shows the way to the last
  // pose, and taking one would skip that pose (a sweep) or try the next depth before the last
  // one was seen (a ray search). Nothing is counted either: the grace is in frames at rest.
  if (head.moving) return std::nullopt;
  for (int eye = 0; eye < 2; ++eye) {
    if (!faces.eyes[eye]) continue;
    missing_frames_ = 0;
    // A face that flickers out of one eye for a frame while tracked is no reason to move.
    if (++one_eye_frames_ < 2 && sweep_index_ == 0) return std::nullopt;
    return searchAlongRay(static_cast<geometry::Eye>(eye), *faces.eyes[eye], head);
  }
  one_eye_frames_ = 0;
  if (++missing_frames_ < context_.control.lost_after_frames && sweep_index_ == 0) {
    return std::nullopt;
  }
  return sweep(head);
}

}  // namespace vergence::control

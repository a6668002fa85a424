// Finding the face when not both eyes see it. One eye sees it: look along that eye's ray at
// a depth (first the one its size suggests), so that the other eye turns onto it. Neither
// does: after a few frames' grace, sweep vergence depth and pan through a fixed pattern
// rather than wait. Shared by the automatic controllers.
#pragma once

#include <optional>
#include <vector>

#include "vergence/control/control_context.hpp"
#include "vergence/control/controller.hpp"

namespace vergence::control {

struct SweepPose {
  double pan_deg, depth_mm;
};

class Acquisition {
 public:
  // A real face is about this wide in the detector's box: a depth guess from one eye alone.
  static constexpr double kFaceWidthMm = 150.0;

  explicit Acquisition(const ControlContext& context);
  void setContext(const ControlContext& context) { context_ = context; }

  // Called when not both eyes see the face; nullopt: hold still this frame.
  std::optional<ControlCommand> update(const vision::StereoFaces& faces, const HeadState& head);
  // Both eyes see it again: the next search starts afresh.
  void found();
  void reset();
  bool sweeping() const { return sweep_index_ > 0; }
  int missingFrames() const { return missing_frames_; }
  static std::vector<SweepPose> sweepPattern();
  // The depths tried along one eye's ray, best guess first.
  std::vector<double> rayDepths(geometry::Eye eye, const vision::FaceMeasurement& face,
                                std::optional<double> current_depth) const;

 private:
  std::optional<ControlCommand> searchAlongRay(geometry::Eye eye,
                                               const vision::FaceMeasurement& face,
                                               const HeadState& head);
  std::optional<ControlCommand> sweep(const HeadState& head);

  ControlContext context_;
  int missing_frames_ = 0;   // frames with no face in either eye
  int one_eye_frames_ = 0;
  std::size_t ray_try_ = 0;
  std::size_t sweep_index_ = 0;
};

}  // namespace vergence::control

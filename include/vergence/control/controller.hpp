// The controller interface: one stereo observation and the head's state in, servo targets
// out. Manual, gradual, geometric and fuzzy modes implement it; the loop owns clamping,
// deadband handling and settling (move_planner.hpp, settle_model.hpp).
#pragma once

#include <array>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "vergence/control/control_context.hpp"
#include "vergence/geometry/head_kinematics.hpp"
#include "vergence/vision/stereo_face_finder.hpp"

namespace vergence::control {

// How a joint treats a change smaller than its deadband.
enum class MovePolicy {
  SendAsIs,    // send it (gradual steps accumulate in the target until the horn follows)
  HoldIfSmall, // not worth a move: keep the joint where it is
  Decisive,    // must arrive: overshoot and return so that both moves exceed the deadband
};

struct HeadState {
  HeadState() = default;
  // A head at rest: it was exposed where it was commanded, at `time`.
  HeadState(const geometry::HeadAngles& commanded, double time,
            std::optional<double> depth = std::nullopt)
      : angles(commanded), time_s(time), depth_mm(depth), exposure_s(time),
        exposure_angles(commanded) {}

  geometry::HeadAngles angles;   // commanded (the targets last sent)
  double time_s = 0;
  std::optional<double> depth_mm;  // the latest depth reading, if any
  // When the frame was exposed and where the joints physically were then, as the settle
  // model predicts it. On a frame taken at rest these equal `angles`; on one taken while the
  // horns moved they are where the image was seen from, each with the prediction's one-sigma
  // (degrees, growing with the joint's speed), so a controller can weight what it sees.
  double exposure_s = 0;
  geometry::HeadAngles exposure_angles;
  std::array<double, 4> exposure_sigma_deg{};  // pan, tilt, left, right; 0 at rest
  bool moving = false;                          // some joint was predicted in motion
};

// The frame's grey images (left, right; 8 bit, one channel), for a controller that reads the
// images itself. Borrowed for one update: the buffers are reused by the next frame.
struct EyeImages {
  std::array<cv::Mat, 2> gray;
};

struct ControlCommand {
  geometry::HeadAngles angles;
  std::array<MovePolicy, 4> policy{MovePolicy::SendAsIs, MovePolicy::SendAsIs,
                                   MovePolicy::SendAsIs, MovePolicy::SendAsIs};
  bool fixation = false;   // a geometric fixation (counted), not a search or a step
  std::string reason;      // "fixate", "step", "ray search", "sweep"
};

// What a frame taken while the horns moved must meet before a controller sees it.
struct MovingFrames {
  // Every joint's predicted angle known to within this share of the convergence tolerance
  // (in pixels of image motion).
  double sigma_share_of_tolerance = 0.5;
  // Also while a decisive move's second half is still to be sent (its via on the way).
  bool before_return = false;
};

class Controller {
 public:
  virtual ~Controller() = default;
  virtual std::string name() const = 0;
  // Called once per settled frame; nullopt holds the head still.
  virtual std::optional<ControlCommand> update(const vision::StereoFaces& faces,
                                               const HeadState& head) = 0;
  // A controller that reads the images itself (fuzzy: the ZNCC of the eyes' central windows)
  // says so, and the loop then calls the update below with the frame's grey images instead;
  // for the other modes the loop hands over nothing and pays nothing.
  virtual bool wantsImages() const { return false; }
  virtual std::optional<ControlCommand> updateWithImages(const vision::StereoFaces& faces,
                                                         const HeadState& head,
                                                         const EyeImages& images) {
    (void)images;
    return update(faces, head);
  }
  // Start again (after recenter or a mode change).
  virtual void reset() = 0;
  // One fixation on request (the seed's space key); false when the mode has none.
  virtual bool requestFixation() { return false; }
  virtual void setContext(const ControlContext& context) = 0;
  // Which frames taken while the horns moved this controller is handed. The default suits one
  // that aims from a single frame's view, which would turn the pose's error into a move of its
  // own; one that filters many frames, each weighted by its sigma, can take more.
  virtual MovingFrames movingFrames() const { return {}; }
};

// Both eyes see the face within the tolerance of their principal points, as far as the joints
// can bring them: horizontally per eye, vertically the pair's mean (see worstOffsetPx).
bool facesOnTarget(const vision::StereoFaces& faces,
                   const std::array<geometry::CameraModel, 2>& cameras, double tolerance_px);
// The larger of the eyes' offsets from their principal points, each eye's horizontal offset
// taken with the pair's mean vertical one (inf without both faces).
double worstOffsetPx(const vision::StereoFaces& faces,
                     const std::array<geometry::CameraModel, 2>& cameras);

}  // namespace vergence::control

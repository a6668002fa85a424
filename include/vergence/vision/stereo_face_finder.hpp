// Both eyes' face search for one stereo frame: the two trackers run in parallel, the stereo
// choice picks one face per eye, and patch correlation does the rest below a pixel: the left
// eye's face point is held on the same spot of the face from frame to frame (an anchor patch,
// not the detector box, whose centre jitters by pixels), and the right eye's centre is that
// same spot found in the right image.
#pragma once

#include <array>
#include <memory>
#include <optional>

#include <opencv2/core.hpp>

#include "vergence/config/config.hpp"
#include "vergence/rig/helper_thread.hpp"
#include "vergence/rig/stereo_camera.hpp"
#include "vergence/rig/thread_guard.hpp"
#include "vergence/vision/face_tracker.hpp"
#include "vergence/vision/stereo_face_chooser.hpp"
#include "vergence/vision/subpixel_match.hpp"

namespace vergence::vision {

struct FaceMeasurement {
  cv::Rect2d box;
  cv::Point2d centre;   // sub-pixel; in the right eye the left's face point when refined
  bool tracked = false;
  double detect_ms = 0;
  int neighbours = 0;
};

struct StereoFaces {
  std::array<std::optional<FaceMeasurement>, 2> eyes;  // left, right
  std::optional<double> match_score;                   // set when the centres were refined
  std::optional<double> pair_likeness;                 // the two boxes' pictures, when paired
  bool pair_refused = false;                           // paired by the boxes, not by the faces
  std::array<std::size_t, 2> candidates{};             // faces each eye's detector returned
  double detect_ms = 0;                                // both eyes, wall time
  bool both() const { return eyes[0] && eyes[1]; }
};

class StereoFaceFinder {
 public:
  StereoFaceFinder(const DetectorConfig& config, int lost_after_frames);

  // A search that throws (in either eye's task) is logged and counted with the eye named, and
  // rethrown to the caller as std::runtime_error("face search, <eye> eye: ...").
  // `head_at_rest`: the frame was exposed with every joint still, so the face's motion in the
  // image is its own (the followed point is tied to the face's centre only then).
  StereoFaces find(const rig::StereoFrame& frame, bool head_at_rest = true);
  // The head turned: shift each eye's track by the image motion it causes.
  void shift(const std::array<cv::Point2d, 2>& delta_px, double sigma_px);
  void reset();
  bool tracking(int eye) const { return trackers_[eye].tracking(); }
  // The last frame's grey image of an eye, as the search saw it; valid until the next find().
  const cv::Mat& gray(int eye) const { return gray_[eye]; }
  rig::FailureRecord failures() const { return failures_->snapshot(); }

 private:
  // The left face as first seen: its box centre is the face point followed. The point held by
  // patch correlation is smooth but keeps whatever offset its anchor box had from the face's
  // centre (that box's jitter), and gathers more each time it is anchored afresh at a new
  // scale (a patch matched at another scale peaks a little off its centre): on the seed-like
  // head, after calibration samples at 22, 45 and 110 cm, it stood 6.5 px above the simulated
  // face's centre at 60 cm, and calibration had learnt that as a tilt offset. The detector's
  // box centre jitters by pixels but has no such drift, so the held point's mean offset from it
  // (`tie_px`) says where the face's centre is, and the point is moved there (`applied_px`).
  struct Anchor {
    cv::Mat gray;
    cv::Rect2d box;
    cv::Point2d tie_px{};      // mean of (box centre - held point)
    cv::Point2d recent_tie_px{};  // the same over the last kWidthFrames frames
    cv::Point2d applied_px{};  // added to the held point: towards tie_px while the face moves
    int frames = 0;            // frames in tie_px's mean, up to kTieFrames
    double width_px = 0;       // the boxes' mean width, over the last kWidthFrames frames
    std::optional<cv::Point2d> last_held;
  };
  static constexpr int kTieFrames = 30;
  static constexpr int kWidthFrames = 5;
  // The point moves towards the centre by at most this share of the face's own motion in the
  // image that frame, and not at all below kStillPx (the match's own jitter at rest).
  // And by at most kTieStepPx a frame, so that a fixation's jump of the eyes (the face
  // crossing half the image in a frame) does not move the point it was aimed by: at 0.1 of
  // the motion without it, 1 fixation in 18 took a third command for one eye.
  static constexpr double kTieShareOfMotion = 0.1;
  static constexpr double kTieStepPx = 0.2;
  static constexpr double kStillPx = 0.3;
  // A renewed anchor moves onto the last kWidthFrames boxes' centre when that is further from
  // the point than this share of the face's width: the boxes jitter by about 1 % of it, their
  // mean by half that, so a jump is a real offset (6.4 % when the point had stayed behind),
  // and a jump for nothing would cost a converging head one more move.
  static constexpr double kRenewJumpShare = 0.03;
  // Below it, and with no match for the face point, two detections are two different faces
  // (faceBoxLikeness's figures).
  static constexpr double kMinPairLikeness = 0.6;
  void refuseDifferentFaces(StereoFaces& faces);
  void holdLeftPoint(FaceMeasurement& left, bool head_at_rest);
  EyeSearch searchEye(int eye, const rig::Frame& frame);

  std::array<FaceTracker, 2> trackers_;
  std::array<cv::Mat, 2> gray_;
  std::optional<Anchor> anchor_;
  // Held by pointer so that the finder stays movable (it is replaced when the detector changes).
  std::unique_ptr<rig::HelperThread> helper_ = std::make_unique<rig::HelperThread>();
  std::shared_ptr<rig::FailureLog> failures_ = std::make_shared<rig::FailureLog>("face search");
};

}  // namespace vergence::vision

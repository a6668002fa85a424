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
  StereoFaces find(const rig::StereoFrame& frame);
  // The head turned: shift each eye's track by the image motion it causes.
  void shift(const std::array<cv::Point2d, 2>& delta_px, double sigma_px);
  void reset();
  bool tracking(int eye) const { return trackers_[eye].tracking(); }
  // The last frame's grey image of an eye, as the search saw it; valid until the next find().
  const cv::Mat& gray(int eye) const { return gray_[eye]; }
  rig::FailureRecord failures() const { return failures_->snapshot(); }

 private:
  // The left face as first seen: its box centre is the face point followed.
  struct Anchor {
    cv::Mat gray;
    cv::Rect2d box;
  };
  // Below it, and with no match for the face point, two detections are two different faces
  // (faceBoxLikeness's figures).
  static constexpr double kMinPairLikeness = 0.6;
  void refuseDifferentFaces(StereoFaces& faces);
  void holdLeftPoint(FaceMeasurement& left);
  EyeSearch searchEye(int eye, const rig::Frame& frame);

  std::array<FaceTracker, 2> trackers_;
  std::array<cv::Mat, 2> gray_;
  std::optional<Anchor> anchor_;
  // Held by pointer so that the finder stays movable (it is replaced when the detector changes).
  std::unique_ptr<rig::HelperThread> helper_ = std::make_unique<rig::HelperThread>();
  std::shared_ptr<rig::FailureLog> failures_ = std::make_shared<rig::FailureLog>("face search");
};

}  // namespace vergence::vision

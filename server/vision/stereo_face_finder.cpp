// Both eyes' face search, stereo choice and sub-pixel refinement for one stereo frame.
#include "vergence/vision/stereo_face_finder.hpp"

#include <chrono>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace vergence::vision {

namespace {

void toGray(const cv::Mat& image, cv::Mat& gray) {
  if (image.channels() == 1) {
    gray = image;
  } else {
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  }
}

cv::Point2d centreOf(const cv::Rect2d& box) {
  return {box.x + box.width / 2, box.y + box.height / 2};
}

}  // namespace

StereoFaceFinder::StereoFaceFinder(const DetectorConfig& config, int lost_after_frames)
    : trackers_{FaceTracker(config, lost_after_frames), FaceTracker(config, lost_after_frames)} {}

// The top of each eye's task: a failure names the eye and is counted before it goes on to the
// loop, which stops the head and restarts.
EyeSearch StereoFaceFinder::searchEye(int eye, const rig::Frame& frame) {
  try {
    toGray(frame.image, gray_[eye]);
    return trackers_[eye].search(gray_[eye], frame.timestamp_s);
  } catch (...) {
    const std::string what = std::string(eye == 0 ? "left" : "right") +
                             " eye: " + rig::describeCurrentException();
    failures_->record(what);
    throw std::runtime_error("face search, " + what);
  }
}

StereoFaces StereoFaceFinder::find(const rig::StereoFrame& frame) {
  const auto start = std::chrono::steady_clock::now();
  // The right eye on the helper thread while this one does the left: each tracker owns its
  // own cascade, so nothing is shared between them. A failure on either side reaches the
  // caller only after both searches have finished: the right one uses the frame and gray_.
  EyeSearch right_search;
  helper_->start([&] { right_search = searchEye(1, frame.right); });
  EyeSearch left_search;
  try {
    left_search = searchEye(0, frame.left);
  } catch (...) {
    helper_->waitQuietly();
    throw;
  }
  helper_->wait();
  const std::array<const EyeSearch*, 2> searches{&left_search, &right_search};

  const StereoChoice choice = chooseStereoFaces(
      {left_search.candidates, right_search.candidates},
      {trackers_[0].prediction(), trackers_[1].prediction()});
  StereoFaces faces;
  for (int eye = 0; eye < 2; ++eye) {
    faces.candidates[eye] = searches[eye]->candidates.size();
    if (!choice[eye]) continue;
    const Detection& d = searches[eye]->candidates[*choice[eye]];
    const cv::Rect2d box(d.box);
    faces.eyes[eye] = FaceMeasurement{box, centreOf(box), searches[eye]->tracked,
                                      searches[eye]->detect_ms, d.neighbours};
  }
  if (faces.eyes[0]) holdLeftPoint(*faces.eyes[0]);
  if (faces.both()) {
    const cv::Point2d c = faces.eyes[0]->centre;
    const cv::Size2d size = faces.eyes[0]->box.size();
    const cv::Rect2d around(c.x - size.width / 2, c.y - size.height / 2, size.width, size.height);
    auto match = matchFacePatch(gray_[0], around, gray_[1], faces.eyes[1]->centre);
    if (match) {
      faces.eyes[1]->centre = faces.eyes[0]->centre + match->offset;
      faces.match_score = match->score;
    }
    refuseDifferentFaces(faces);
  }
  for (int eye = 0; eye < 2; ++eye) {
    trackers_[eye].accept(faces.eyes[eye] ? std::optional<cv::Rect2d>(faces.eyes[eye]->box)
                                          : std::nullopt);
  }
  faces.detect_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return faces;
}

// The boxes agree in height and size, which two people side by side can as well as one face
// seen twice; their pictures do not. A pair whose face point was not found in the right image
// and whose boxes do not look alike either keeps the left eye's face (the point followed) and
// the right eye reports none: no depth is read from the two, and the right tracker lets go and
// searches again. Both tests, because either alone fails on one face now and then: the point's
// search leaves the image near its edge, and the boxes' pictures of one face came down to 0.62
// in the simulated depth protocol (where the point's match failed, to 0.90 only).
void StereoFaceFinder::refuseDifferentFaces(StereoFaces& faces) {
  faces.pair_likeness =
      faceBoxLikeness(gray_[0], faces.eyes[0]->box, gray_[1], faces.eyes[1]->box);
  if (faces.match_score) return;
  if (faces.pair_likeness && *faces.pair_likeness < kMinPairLikeness) {
    faces.eyes[1].reset();
    faces.pair_refused = true;
  }
}

void StereoFaceFinder::holdLeftPoint(FaceMeasurement& left) {
  if (anchor_) {
    const auto match = matchFacePatch(anchor_->gray, anchor_->box, gray_[0], left.centre);
    if (match) {
      left.centre = centreOf(anchor_->box) + match->offset;
      // The face grew or shrank (it moved in depth): the same point, anchored afresh at the
      // new scale, so that the point followed never jumps.
      const double ratio = left.box.width / anchor_->box.width;
      if (ratio < 0.8 || ratio > 1.25) {
        const cv::Size2d size = left.box.size();
        anchor_ = Anchor{gray_[0].clone(), cv::Rect2d(left.centre.x - size.width / 2,
                                                      left.centre.y - size.height / 2,
                                                      size.width, size.height)};
      }
      return;
    }
  }
  anchor_ = Anchor{gray_[0].clone(), left.box};
}

void StereoFaceFinder::shift(const std::array<cv::Point2d, 2>& delta_px, double sigma_px) {
  for (int eye = 0; eye < 2; ++eye) trackers_[eye].shift(delta_px[eye], sigma_px);
}

void StereoFaceFinder::reset() {
  for (auto& tracker : trackers_) tracker.reset();
  anchor_.reset();
}

}  // namespace vergence::vision

// Both eyes' face search, stereo choice and sub-pixel refinement for one stereo frame.
#include "vergence/vision/stereo_face_finder.hpp"

#include <algorithm>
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

StereoFaces StereoFaceFinder::find(const rig::StereoFrame& frame, bool head_at_rest) {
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
  if (faces.eyes[0]) holdLeftPoint(*faces.eyes[0], head_at_rest);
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

void StereoFaceFinder::holdLeftPoint(FaceMeasurement& left, bool head_at_rest) {
  if (anchor_) {
    const auto match = matchFacePatch(anchor_->gray, anchor_->box, gray_[0], left.centre);
    if (match) {
      const cv::Point2d held = centreOf(anchor_->box) + match->offset;
      // Where the face's centre is, from the boxes: a running mean over the first frames, then
      // a moving one, so that it follows what the held point gathers as the scale changes.
      anchor_->frames = std::min(anchor_->frames + 1, kTieFrames);
      const cv::Point2d box_offset = centreOf(left.box) - held;
      anchor_->tie_px += (box_offset - anchor_->tie_px) / anchor_->frames;
      anchor_->recent_tie_px +=
          (box_offset - anchor_->recent_tie_px) / std::min(anchor_->frames, kWidthFrames);
      // The point goes there only as fast as the face moves in the image: a face at rest keeps
      // a still point (a converged head is not sent after the boxes' mean as it settles), a
      // followed face is brought onto its centre within a few frames. Only on frames exposed
      // with the head at rest: its own moves move the face in the image too, and counted as
      // the face's motion the correction fed itself (geometric sent 11 commands after reading
      // a still face at 30 cm on a seed-like head).
      const double motion_px = anchor_->last_held ? cv::norm(held - *anchor_->last_held) : 0.0;
      anchor_->last_held = held;
      if (head_at_rest && motion_px > kStillPx) {
        const cv::Point2d gap = anchor_->tie_px - anchor_->applied_px;
        const double step =
            std::min({cv::norm(gap), kTieShareOfMotion * motion_px, kTieStepPx});
        if (step > 0) anchor_->applied_px += gap * (step / cv::norm(gap));
      }
      left.centre = held + anchor_->applied_px;
      // The face grew or shrank (it moved in depth): anchored afresh at the new scale, on the
      // last few boxes' centre. Judged by the boxes' mean width: a face near the middle of two
      // of the detector's scales gets boxes of either (43 and 57 px at 110 cm), and judged box
      // by box it was anchored afresh on almost every frame. Anchored on the point held rather
      // than on the boxes, each renewal carried what the match at the old scale had put off
      // the centre into the new anchor: straight ahead from 110 to 60 cm the held point stayed
      // where it was while the boxes' centre went 6.5 px down with the face's, and the tie
      // above could not help, since the face did not move across the image.
      anchor_->width_px +=
          (left.box.width - anchor_->width_px) / std::min(anchor_->frames, kWidthFrames);
      const double ratio = anchor_->width_px / anchor_->box.width;
      if (ratio < 0.8 || ratio > 1.25) {
        // Unless the boxes agree with the point to within their own jitter: then the point
        // stays where it is, and the tie above takes it the rest of the way as the face moves.
        if (cv::norm(anchor_->recent_tie_px) > kRenewJumpShare * anchor_->width_px) {
          left.centre = held + anchor_->recent_tie_px;
        }
        const cv::Size2d size(anchor_->width_px,
                              anchor_->width_px * left.box.height / left.box.width);
        Anchor renewed;
        renewed.gray = gray_[0].clone();
        renewed.box = cv::Rect2d(left.centre.x - size.width / 2, left.centre.y - size.height / 2,
                                 size.width, size.height);
        renewed.width_px = anchor_->width_px;
        renewed.last_held = left.centre;
        anchor_ = std::move(renewed);
      }
      return;
    }
  }
  anchor_.emplace();
  anchor_->gray = gray_[0].clone();
  anchor_->box = left.box;
  anchor_->width_px = left.box.width;
}

void StereoFaceFinder::shift(const std::array<cv::Point2d, 2>& delta_px, double sigma_px) {
  for (int eye = 0; eye < 2; ++eye) trackers_[eye].shift(delta_px[eye], sigma_px);
}

void StereoFaceFinder::reset() {
  for (auto& tracker : trackers_) tracker.reset();
  anchor_.reset();
}

}  // namespace vergence::vision

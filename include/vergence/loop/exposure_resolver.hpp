// When, within its exposure window, a frame taken while the head moved was exposed, read off
// the frame itself.
//
// A latency learnt from the head's moves is known only to about a frame period: the loop
// commands at the same phase of the frame clock every time, so its moves all bound the latency
// alike and none narrows the window (161-194 ms for a 150 ms camera). At speed a window that
// long holds a neck step on nearly every frame, and the pose's sigma, half the step, refused
// half the frames of a 300 mm/s figure-eight. But the step shows in the image: the background
// moves as one (view_shift.hpp), and where it stands against a reference frame whose pose is
// known (one exposed at rest, or one placed this way between two steps) says where the head
// looked. Each offset within the window predicts that shift from the settle model; the offsets
// whose prediction the image repeats are where the frame was exposed. (Against the previous
// frame instead, a steady pursuit's equal steps cancel: one step lies between any two frames
// whatever the offset.) A face moving by itself pulls the whole view's shift by a pixel or two;
// where the offsets' predictions differ by less than that the frame decides nothing, and
// there the step is too small to matter.
//
// Decided frames' bounds go to a vote (latency_vote.hpp) as the moves' do, and where most agree
// places the frames that decide nothing too.
#pragma once

#include <array>
#include <optional>
#include <utility>

#include <opencv2/core.hpp>

#include "vergence/config/config.hpp"
#include "vergence/control/settle_model.hpp"
#include "vergence/loop/latency_vote.hpp"
#include "vergence/loop/view_shift.hpp"
#include "vergence/rig/camera_timing.hpp"
#include "vergence/rig/stereo_camera.hpp"

namespace vergence::loop {

struct ExposureResolverOptions {
  double step_s = 0.001;  // offsets tried across the window
  // Offsets whose predicted shift is within this of the best one's stay in the window.
  double match_px = 2.0;
  // When even the best prediction misses the image by more (the face filled the view, a
  // dropped frame, a horn that did not move as modelled), the image decides nothing.
  double worst_px = 4.0;
  double worst_share = 0.1;  // and this share of the turn from the reference
  // Timing left either side of the vote's window: the offsets' step, a frame pair's jitter.
  double margin_s = 0.002;
  // A frame becomes the reference when its modelled view varies by at most this over its
  // window, and is one no longer when this old (the scene moves on) or the view has turned
  // so far from it that the profiles barely overlap (this share of the image's width).
  double reference_px = 1.0;
  double reference_age_s = 1.5;
  double reach_share = 0.3;
};

struct ResolvedExposure {
  rig::ExposureEstimate estimate;  // the window, narrowed or as it was
  // The image placed the exposure within part of the window: this frame's, or the vote of
  // the frames before it.
  bool narrowed = false;
  // This frame's own image showed the view where the settle model puts it within the
  // narrowed window: a horn slower than configured would have shown, so the model's allowance
  // for one is not needed on this frame (frame_timing.hpp). (The image's own error, a few
  // pixels from a moving face and the head's scale errors, is too coarse to be the pose's
  // sigma: the model's spread over the narrowed window is that.)
  bool verified = false;
  // When this camera's frames are exposed, as the decided frames agree (the vote's centre):
  // the same offset for every frame, so that the times between measurements stay true (a
  // frame's own window, narrowed to whichever side of a step it saw, would jitter them by
  // half a frame period and the pursuit's velocity with them); nullopt before they agree.
  std::optional<double> dated_s;
};

class ExposureResolver {
 public:
  explicit ExposureResolver(ExposureResolverOptions options = {});

  // One eye's frame and its exposure window (the estimate +- its uncertainty). `learnt`: the
  // window is a learnt latency's (nothing else is narrowed); `moving`: the frame was taken
  // while the head moved (only those can show where in the window they were exposed). A frame
  // whose view comes out known becomes the reference for the next.
  ResolvedExposure resolve(int eye, const rig::Frame& frame, rig::ExposureEstimate window,
                           bool learnt, bool moving, const control::SettleModel& settle,
                           const ServosConfig& servos, double fx);
  void forget();
  // Where the vote places an eye's exposures within its window (offsets from the window's
  // centre, seconds), once enough decided frames agree.
  std::optional<std::pair<double, double>> agreedOffsets(int eye) const;

 private:
  struct Reference {
    ViewProfile profile;
    cv::Point2d view_deg;  // the eye's modelled view direction at its exposure
    cv::Size size;
    double time_s = 0;     // its exposure
  };
  // This frame's own verdict: the offsets (from the window's centre) its image allows.
  struct Verdict {
    enum Kind { Nothing, Placed, Contradicted } kind = Nothing;
    double low_s = 0, high_s = 0;
    double residual_px = 0;  // how far the prediction at the window's centre missed the image
  };
  void updateAgreed(int eye);
  Verdict decide(const ViewProfile& now, const Reference& reference, int eye,
                 rig::ExposureEstimate window, const control::SettleModel& settle,
                 const ServosConfig& servos, double fx, int width);

  ExposureResolverOptions options_;
  std::array<std::optional<Reference>, 2> reference_;
  // Decided frames' bounds, as offsets above the window's bottom; the window they are taken
  // in (a new one, a latency learnt afresh, starts the vote again).
  std::array<LatencyVote, 2> votes_{LatencyVote(30, 5, 0.75), LatencyVote(30, 5, 0.75)};
  std::array<double, 2> vote_window_s_{-1, -1};
  std::array<std::optional<std::pair<double, double>>, 2> agreed_;
};

}  // namespace vergence::loop

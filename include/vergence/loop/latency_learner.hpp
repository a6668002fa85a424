// A camera's latency learnt from the head's own moves, while it works: nobody has to run the
// timing procedure first, and a camera whose frames carry no usable stamp (arrivals, an IP
// camera's clock) stops costing the loop a third of a second after every move.
//
// Each move that turns an eye's view by a few pixels is an experiment: the frame in hand when
// the command went out shows the old view (it was exposed at rest); every frame after it is
// compared with it (view_shift.hpp: the background, most of the view, moves as one); the last
// frame that still shows the old view and the first that shows the move bound the latency
// between them, given when the horn started (the command, the Maestro's dead time, and the
// motion model's time to turn the view by the threshold). LatencyVote turns many such bounds
// into one value; too long is the safe side, so its top is applied.
#pragma once

#include <array>
#include <optional>

#include <opencv2/core.hpp>

#include "vergence/config/config.hpp"
#include "vergence/control/settle_model.hpp"
#include "vergence/loop/latency_vote.hpp"
#include "vergence/loop/view_shift.hpp"
#include "vergence/rig/stereo_camera.hpp"

namespace vergence::loop {

struct LatencyLearnerOptions {
  double still_px = 1.0;       // a frame this close to the reference still shows the old view
  // A frame shows the move when it has shifted along the predicted way by this part of the
  // predicted shift: a face moving by itself, or noise, pulls the whole view's phase
  // correlation by a pixel or two, never across and by half of a real move.
  double moved_fraction = 0.5;
  double min_view_px = 4.0;    // moves that turn a view by less teach nothing
  double dead_time_s = 0.005;  // the Maestro's next 10 ms update on average, then the servo
  double timeout_s = 1.0;      // a move that never shows (held by the deadband) is dropped
  double reapply_s = 0.005;    // a new consensus this far from the applied value is applied
};

struct EyeLatencyLearning {
  std::size_t moves = 0;                    // bounds in the vote
  std::optional<LatencyConsensus> consensus;
  std::optional<double> applied_s;          // what this learner last applied
  // How much shorter than the applied value the latency may be, as the moves now agree
  // (the applied top minus the consensus's bottom): the window a frame's exposure lies in.
  std::optional<double> spreadS() const;
};

class LatencyLearner {
 public:
  explicit LatencyLearner(LatencyLearnerOptions options = {});

  // Every frame the loop receives, before anything is decided on it. `applied_s`: the latency
  // each camera subtracted from this frame's stamp (0 while unknown), so that its raw stamp is
  // known whatever has been applied since.
  void observe(const rig::StereoFrame& frame, const std::array<double, 2>& applied_s);
  // A command sent at `time_s` (after `settle` was told of it). `learn[eye]`: whether that
  // camera's latency is this learner's to set (unknown, or set by it). `reference_at_rest`: the
  // newest observed frame was exposed, however late its camera, while no joint moved.
  void commanded(double time_s, const control::SettleModel& settle, const ServosConfig& servos,
                 const std::array<double, 2>& fx, const std::array<bool, 2>& learn,
                 bool reference_at_rest);
  // A latency to apply to a camera, once per change.
  std::optional<double> takeUpdate(int eye);
  // Forget the applied value (someone else set the camera's latency): learning goes on, and a
  // consensus is offered again.
  void released(int eye);
  EyeLatencyLearning learning(int eye) const;

  // The time a joint-space move first turns an eye's view by `px` (nullopt if it never does),
  // and by how much it turns it in all (px).
  struct ViewMove {
    cv::Point2d shift_px;            // where the move takes the image's content
    std::optional<double> onset_s;   // when it has moved it by `px`
  };
  static ViewMove viewMove(int eye, double time_s, const control::SettleModel& settle,
                           const ServosConfig& servos, double fx, double px);

 private:
  struct Experiment {
    bool active = false;
    double command_s = 0;
    double onset_s = 0;
    double low_s = -1e9;  // the latency is above this (frames that still showed the old view)
    cv::Point2d expected_px;  // the move's shift of the image (full size)
    ViewProfile reference;
  };
  struct Newest {
    std::array<cv::Mat, 2> image;
    bool valid = false;
  };

  LatencyLearnerOptions options_;
  std::array<Experiment, 2> experiments_{};
  std::array<LatencyVote, 2> votes_{LatencyVote(), LatencyVote()};
  std::array<std::optional<double>, 2> applied_{};
  std::array<std::optional<double>, 2> update_{};
  Newest newest_;
};

}  // namespace vergence::loop

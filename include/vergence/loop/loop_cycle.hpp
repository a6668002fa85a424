// One control cycle and the state it carries between frames: the loop thread's side of
// ControlLoop. Everything here runs on whichever thread calls step(); only status() and
// depthHistory() are read from other threads, as copies under a short lock.
#pragma once

#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "vergence/config/config.hpp"
#include "vergence/control/control_context.hpp"
#include "vergence/control/controller.hpp"
#include "vergence/control/depth_estimator.hpp"
#include "vergence/control/move_planner.hpp"
#include "vergence/control/settle_model.hpp"
#include "vergence/geometry/head_calibration.hpp"
#include "vergence/loop/frame_sink.hpp"
#include "vergence/loop/exposure_resolver.hpp"
#include "vergence/loop/frame_timing.hpp"
#include "vergence/loop/latency_learner.hpp"
#include "vergence/loop/loop_status.hpp"
#include "vergence/loop/pulse_readback.hpp"
#include "vergence/rig/rig.hpp"
#include "vergence/vision/stereo_face_finder.hpp"

namespace vergence::loop {

class LoopCycle {
 public:
  // Readings averaged for depth_mm while a fixation holds (cleared by every move).
  static constexpr std::size_t kDepthAverage = 5;
  // Cameras whose frames' timing is more uncertain than this (a latency unknown) are not told
  // still by the settle model alone, nor measured while moving. (A learnt latency leaves a few
  // milliseconds here; the window its moves agree on comes on top, in exposureWindows.)
  static constexpr double kUncertainTimingS = 0.010;
  // Its depth is left out when the angles' uncertainty alone makes it this uncertain.
  static constexpr double kMostMovingDepthShare = 0.05;
  // A configured latency is said to be wrong when this many moves agree on a window it lies
  // this far outside (the moves' own bounds carry the servo's dead time, a few milliseconds).
  static constexpr std::size_t kCheckAgreeingMoves = 5;
  static constexpr double kCheckMarginS = 0.020;

  LoopCycle(const Config& config, rig::Rig& rig, FrameSink* sink);

  std::optional<rig::StereoFrame> waitFrame(double timeout_s);
  void noFrame();
  void process(const rig::StereoFrame& frame);

  void setMode(const std::string& mode);
  void jog(Joint joint, double delta_deg);
  void recenter();
  void lookAt(const cv::Vec3d& point_mm);
  void lookAtPixel(geometry::Eye eye, cv::Point2d pixel, std::optional<double> depth_mm);
  void requestFixation();
  // Applies what calibration learnt (empty: the configuration's nominal head) from now on.
  void setCalibration(const geometry::HeadCalibration& calibration);
  void setParameters(double baseline_mm, double hfov_deg, const ControlConfig& control,
                     const DetectorConfig& detector);

  // After a failure: the next frame starts from neutral again, with fresh tracks and
  // controller (the state the failure left may be half updated).
  void restart();

  bool insideImage(cv::Point2d pixel) const;
  double framesPerSecond() const { return config_.cameras.fps; }
  LoopStatus status() const;
  std::vector<DepthSample> depthHistory() const;

 private:
  void ensureStarted();
  void rebuildContext();
  void send(const rig::JointPositions& targets);
  void adopt(const PulseReadback::Adoption& actual);
  void commandAngles(const geometry::HeadAngles& angles);
  void apply(const control::ControlCommand& command, const vision::StereoFaces& faces,
             const geometry::HeadAngles& seen_from);
  void keepPendingReturn(const control::MovePlan& plan);
  void shiftTracks(const vision::StereoFaces& faces, const geometry::HeadAngles& from,
                   const geometry::HeadAngles& to);
  struct DepthReadingSample {
    double depth_mm = 0, sigma_mm = 0;
    bool moving = false;  // from a frame taken while the horns moved
  };
  void measureDepth(const vision::StereoFaces& faces, const control::HeadState& head,
                    double time_s);
  static double meanDepth(const std::vector<DepthReadingSample>& readings);
  std::array<rig::ExposureEstimate, 2> exposureWindows(const rig::StereoFrame& frame) const;
  void resolveExposures(const rig::StereoFrame& frame, bool moving);
  ExposurePose poseAt() const;
  // `return_pending_allowed`: certain enough to send a pending return from (not to measure).
  bool poseCertain(const rig::StereoFrame& frame, const ExposurePose& pose,
                   bool return_pending_allowed = false) const;
  bool atTargets(double exposure_s) const;
  void sendReturn();
  void updateTarget(const vision::StereoFaces& faces);
  void publish(const rig::StereoFrame& frame, double time_s, bool processed, bool settling);
  bool stillConfirmed(double exposure_s, const vision::StereoFaces& faces);
  geometry::HeadAngles angles() const;
  void learnLatency(const rig::StereoFrame& frame);
  bool checkConfiguredLatency(int eye, const rig::CameraState& camera);
  void replaceConfiguredLatency(int eye, const rig::CameraState& camera,
                                const rig::Frame& frame);
  double doubtedUncertainty(int eye, const rig::Frame& frame) const;

  Config config_;
  rig::Rig& rig_;
  FrameSink* sink_;
  geometry::HeadCalibration calibration_;
  control::ControlContext context_;
  std::unique_ptr<control::Controller> controller_;
  vision::StereoFaceFinder finder_;
  control::SettleModel settle_;
  PulseReadback readback_;
  ExposureResolver resolver_;
  // This frame's, from resolveExposures(): each eye's exposure window; whether the image
  // narrowed both, and whether both eyes' own images showed the views the model predicts;
  // and when the frame was exposed, as best known.
  std::array<rig::ExposureEstimate, 2> windows_{};
  bool windows_narrowed_ = false;
  bool windows_verified_ = false;
  double dated_exposure_s_ = 0;
  std::uint64_t timed_by_image_ = 0;  // moving frames whose windows the image narrowed
  int width_, height_;

  bool started_ = false;
  rig::JointPositions targets_{};
  std::optional<rig::JointPositions> pending_return_;  // the second half of an overshoot
  control::Approach approach_{};  // the side each horn last arrived from (move_planner.hpp)
  // After a move, on cameras whose timing is uncertain: the faces of the last frame the settle
  // model passed, which the next must repeat before the head counts as at rest.
  bool still_check_ = false;
  int still_looks_ = 0;
  double still_since_s_ = 0;  // the first held frame's exposure
  std::array<std::optional<cv::Point2d>, 2> still_reference_;
  // Where the move puts a still face in each eye, and how far it shifts it: frames exposed
  // before the horns started are still too, and must not pass for frames after the move.
  std::array<std::optional<cv::Point2d>, 2> still_expected_;
  std::array<double, 2> still_shift_px_{};
  std::uint64_t still_checks_ = 0;  // frames held back by it
  std::array<std::optional<FaceBox>, 2> faces_;
  std::vector<DepthReadingSample> readings_;  // depth readings since the last move
  std::optional<control::DepthReading> depth_;
  std::optional<double> depth_mean_mm_;
  bool converged_ = false;
  bool had_target_ = false;
  int missing_frames_ = 0;
  std::string target_ = "searching";
  double last_frame_time_ = -1;
  double loop_hz_ = 0;
  double latency_ms_ = 0;
  double command_latency_ms_ = 0;
  double detect_ms_ = 0;
  std::uint64_t frame_ = 0;     // processed stereo frames (the contract's `frame`)
  std::uint64_t received_ = 0;
  std::uint64_t skipped_ = 0;
  std::uint64_t processed_ = 0;
  std::uint64_t pairs_refused_ = 0;  // two eyes' detections that were two different faces
  std::uint64_t moving_ = 0;    // of those, taken while the horns moved
  std::uint64_t fixations_ = 0;
  std::array<JointStatus, 4> joints_{};
  // Each camera's latency, learnt from the moves while the loop works (latency_learner.hpp),
  // for cameras whose latency nobody else gave; the newest frame's earliest possible exposure.
  LatencyLearner latency_;
  std::array<bool, 2> latency_ours_{};
  // A configured latency, timed against the moves all the same (checkConfiguredLatency).
  std::array<bool, 2> latency_checked_{};
  std::array<bool, 2> latency_contradicted_{};
  std::array<bool, 2> latency_warned_{};
  // A configured latency the moves bore out; until then its frames are timed as if it were
  // unknown (doubtedUncertainty).
  std::array<bool, 2> latency_confirmed_{};
  // How uncertain each eye's frame in hand is about its exposure, as this loop takes it: the
  // camera's own figure, or an unconfirmed configured latency's doubt.
  std::array<double, 2> timing_uncertainty_s_{};
  // The configured latency a camera's moves contradicted, replaced (replaceConfiguredLatency).
  std::array<std::optional<double>, 2> replaced_configured_s_{};
  double newest_earliest_exposure_s_ = -1e9;
  std::string last_command_;
  double last_command_s_ = 0;

  mutable std::mutex status_mutex_;
  LoopStatus status_;
  std::deque<DepthSample> history_;
};

}  // namespace vergence::loop

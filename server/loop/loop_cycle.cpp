// One control cycle: settle check, face search, depth, controller, command, status, publish.
#include "vergence/loop/loop_cycle.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "vergence/control/acquisition.hpp"
#include "vergence/control/aim.hpp"
#include "vergence/control/controller_factory.hpp"
#include "vergence/control/depth_estimator.hpp"
#include "vergence/control/image_motion.hpp"
#include "vergence/control/joint_angles.hpp"
#include "vergence/control/move_planner.hpp"
#include "vergence/geometry/joint_mapping.hpp"
#include "vergence/geometry/triangulation.hpp"
#include "vergence/log/log.hpp"
#include "vergence/loop/frame_timing.hpp"

namespace vergence::loop {

namespace {

std::optional<FaceBox> toFaceBox(const std::optional<vision::FaceMeasurement>& face) {
  if (!face) return std::nullopt;
  return FaceBox{face->box, face->centre, face->tracked, face->detect_ms};
}

}  // namespace

LoopCycle::LoopCycle(const Config& config, rig::Rig& rig, FrameSink* sink)
    : config_(config),
      rig_(rig),
      sink_(sink),
      context_(control::ControlContext::fromConfig(config)),
      controller_(control::makeController(config.control.mode, context_)),
      finder_(config.detector, config.control.lost_after_frames),
      settle_(config.servos, config.control.settle_margin_s),
      readback_(config.servos),
      width_(rig.cameras().width()),
      height_(rig.cameras().height()) {
  if (!controller_) controller_ = control::makeController("manual", context_);
  // The camera pair decides the image size; the models follow it.
  rebuildContext();
  status_.mode = controller_->name();
}

bool LoopCycle::insideImage(cv::Point2d p) const {
  return p.x >= 0 && p.y >= 0 && p.x <= width_ && p.y <= height_;
}

void LoopCycle::ensureStarted() {
  if (started_) return;
  started_ = true;
  // The head starts from neutral (the model assumes the horns are there already), or where
  // the rig knows it is (a replayed recording starts where the recorded head was).
  targets_ = rig_.initialPositions().value_or(control::neutralPositions(config_.servos));
  settle_.reset(targets_, rig_.clock().now());
  rig_.servos().setTargets(targets_);
  targets_ = rig_.servos().lastTargets();
}

geometry::HeadAngles LoopCycle::angles() const { return context_.anglesOf(targets_); }

void LoopCycle::rebuildContext() {
  context_ = control::ControlContext::fromConfig(config_, width_, height_, calibration_);
  controller_->setContext(context_);
}

void LoopCycle::setCalibration(const geometry::HeadCalibration& calibration) {
  calibration_ = calibration;
  rebuildContext();
}

std::optional<rig::StereoFrame> LoopCycle::waitFrame(double timeout_s) {
  ensureStarted();
  return rig_.cameras().next(timeout_s);
}

void LoopCycle::send(const rig::JointPositions& targets) {
  for (int i = 0; i < 4; ++i) {
    if (targets[i] != targets_[i]) ++joints_[i].moves;
  }
  rig_.servos().setTargets(targets);
  last_command_s_ = rig_.clock().now();
  // The controller clamps too; what it sent is what the head will do.
  targets_ = rig_.servos().lastTargets();
  const bool reference_at_rest = settle_.restingOver(newest_earliest_exposure_s_, last_command_s_);
  settle_.commanded(targets_, last_command_s_);
  latency_.commanded(last_command_s_, settle_, config_.servos,
                     {context_.camera(geometry::Eye::Left).fx(), context_.camera(geometry::Eye::Right).fx()},
                     {latency_ours_[0] || latency_checked_[0], latency_ours_[1] || latency_checked_[1]},
                     reference_at_rest);
  still_check_ = true;
  still_looks_ = 0;
  still_reference_ = {};
  still_expected_ = {};  // apply() says where a face goes; a recenter or a jog does not
  readings_.clear();
  converged_ = false;
}

// The head is not where the loop believed (a stored limit of the Maestro, or the watchdog's
// hold): its real pulses become the targets, so angles, depth and the next command start from
// there; readings taken meanwhile described another head.
void LoopCycle::adopt(const PulseReadback::Adoption& actual) {
  targets_ = actual.positions;
  readback_.narrow(config_.servos);
  // The planner works from the control context's copy of the limits: it must see the
  // narrowed ones to stop asking for what the Maestro will not do (and flag the joint).
  rebuildContext();
  // The second half of an approach from below still to come stays inside them too; one that
  // would only send the head where it already is has nothing left to do.
  if (pending_return_) {
    for (Joint joint : kAllJoints) {
      int& qus = (*pending_return_)[static_cast<int>(joint)];
      if (qus != 0) qus = geometry::clampPosition(config_.servos.joint(joint), qus);
    }
    if (*pending_return_ == targets_) pending_return_.reset();
  }
  settle_.reset(targets_, rig_.clock().now());
  readings_.clear();
  converged_ = false;
}

void LoopCycle::restart() {
  started_ = false;
  pending_return_.reset();
  controller_->reset();
  finder_.reset();
  readback_.restart();
  resolver_.forget();
  readings_.clear();
  converged_ = false;
}

void LoopCycle::commandAngles(const geometry::HeadAngles& angles) {
  control::ControlCommand command;
  command.angles = angles;
  const control::MovePlan plan = control::planMove(context_, targets_, command, approach_);
  for (int i = 0; i < 4; ++i) {
    joints_[i].at_limit = plan.at_limit[i];
    joints_[i].below_deadband = plan.below_deadband[i];
  }
  if (plan.empty()) return;
  send(plan.now);
  keepPendingReturn(plan);
  approach_ = plan.approach;
}

// A second command while the first still has its second half to come (jogs of two joints in a
// row, as a calibration's pan step sends them) must not drop that half: the joint would stay
// at its via, arrived from the wrong side, a deadband from where its target says.
void LoopCycle::keepPendingReturn(const control::MovePlan& plan) {
  if (!pending_return_) {
    pending_return_ = plan.then;
    return;
  }
  rig::JointPositions then = plan.then.value_or(plan.now);
  for (int i = 0; i < 4; ++i) {
    if (!plan.moved[i]) then[i] = (*pending_return_)[i];
  }
  pending_return_ = then;
  if (*pending_return_ == plan.now) pending_return_.reset();
}

void LoopCycle::setMode(const std::string& mode) {
  auto controller = control::makeController(mode, context_);
  if (!controller) return;  // validated by the caller
  controller_ = std::move(controller);
  config_.control.mode = mode;
  pending_return_.reset();
}

void LoopCycle::jog(Joint joint, double delta_deg) {
  ensureStarted();
  // The other joints stay as they are (one still on its way from below keeps its via and the
  // return to come); the jogged one moves from where it is going.
  rig::JointPositions from = targets_;
  if (pending_return_) from[static_cast<int>(joint)] = (*pending_return_)[static_cast<int>(joint)];
  geometry::HeadAngles a = context_.anglesOf(from);
  control::jointAngle(a, joint) += delta_deg;
  commandAngles(a);
  last_command_ = "jog";
}

void LoopCycle::recenter() {
  ensureStarted();
  pending_return_.reset();
  commandAngles({});
  controller_->reset();
  finder_.reset();
  last_command_ = "recenter";
}

void LoopCycle::lookAt(const cv::Vec3d& point_mm) {
  ensureStarted();
  if (auto a = control::aimAt(context_, point_mm, angles())) commandAngles(*a);
  last_command_ = "look";
}

void LoopCycle::lookAtPixel(geometry::Eye eye, cv::Point2d pixel, std::optional<double> depth_mm) {
  ensureStarted();
  const geometry::HeadAngles now = angles();
  double depth = 1000.0;  // eyes parallel and nothing measured: a room's distance
  if (depth_mm) {
    depth = *depth_mm;
  } else if (depth_mean_mm_) {
    depth = *depth_mean_mm_;
  } else if (auto fixation = geometry::fixationPoint(context_.head, now)) {
    depth = fixation->depth_mm;
  }
  const auto point =
      context_.head.pointOnRayAtDepth(now, eye, context_.camera(eye).pixelToRay(pixel), depth);
  if (point) lookAt(*point);
}

void LoopCycle::requestFixation() { controller_->requestFixation(); }

void LoopCycle::setParameters(double baseline_mm, double hfov_deg, const ControlConfig& control,
                              const DetectorConfig& detector) {
  const bool detector_changed = detector.cascade != config_.detector.cascade ||
                                detector.scale_factor != config_.detector.scale_factor ||
                                detector.min_neighbors != config_.detector.min_neighbors ||
                                detector.min_size_px != config_.detector.min_size_px ||
                                detector.canny_pruning != config_.detector.canny_pruning ||
                                detector.tracking != config_.detector.tracking ||
                                control.lost_after_frames != config_.control.lost_after_frames;
  const std::string old_mode = config_.control.mode;
  config_.rig.baseline_mm = baseline_mm;
  config_.cameras.hfov_deg = hfov_deg;
  config_.control = control;
  config_.detector = detector;
  settle_.setMargin(control.settle_margin_s);
  if (control.mode != old_mode) setMode(control.mode);
  rebuildContext();
  if (detector_changed) finder_ = vision::StereoFaceFinder(detector, control.lost_after_frames);
}


void LoopCycle::shiftTracks(const vision::StereoFaces& faces, const geometry::HeadAngles& from,
                            const geometry::HeadAngles& to) {
  std::array<cv::Point2d, 2> shifts{};
  double largest = 0;
  for (int eye = 0; eye < 2; ++eye) {
    if (!faces.eyes[eye]) continue;
    const auto& face = *faces.eyes[eye];
    double depth = depth_ ? depth_->depth_mm
                          : context_.camera(static_cast<geometry::Eye>(eye)).fx() *
                                control::Acquisition::kFaceWidthMm / std::max(1.0, face.box.width);
    const auto shift = control::imageShift(context_, static_cast<geometry::Eye>(eye),
                                           face.centre, depth, from, to);
    if (!shift) continue;
    shifts[eye] = *shift;
    largest = std::max(largest, cv::norm(*shift));
    still_expected_[eye] = face.centre + *shift;
    still_shift_px_[eye] = cv::norm(*shift);
  }
  // The shift is known to a tenth of itself (depth and servo accuracy), plus a few pixels.
  finder_.shift(shifts, 3.0 + 0.1 * largest);
}

// `seen_from`: where the head looked from when the faces were seen (the commanded angles at
// rest, the predicted ones on a frame taken while moving): the tracks shift from there.
void LoopCycle::apply(const control::ControlCommand& command, const vision::StereoFaces& faces,
                      const geometry::HeadAngles& seen_from) {
  const control::MovePlan plan = control::planMove(context_, targets_, command, approach_);
  for (int i = 0; i < 4; ++i) {
    joints_[i].at_limit = plan.at_limit[i];
    joints_[i].below_deadband = plan.below_deadband[i];
  }
  if (plan.empty()) return;
  const geometry::HeadAngles from = seen_from;
  send(plan.now);
  keepPendingReturn(plan);
  approach_ = plan.approach;
  shiftTracks(faces, from, context_.anglesOf(plan.then.value_or(plan.now)));
  if (command.fixation) ++fixations_;
  last_command_ = command.reason;
}

// At rest, the reading from the commanded angles, averaged with the others since the move.
// On a frame taken while moving, from the predicted angles, its sigma widened by theirs: it
// stands in only until the first reading at rest (which drops the moving ones, so the depth of a
// fixation is the still frames' alone, as before), weighted by its sigma among the other moving
// ones, and not at all when the angles leave the depth too uncertain.
void LoopCycle::measureDepth(const vision::StereoFaces& faces, const control::HeadState& head,
                             double time_s) {
  auto reading =
      control::estimateDepth(context_, head.exposure_angles, faces, calibration_.vergence_covariance);
  if (!reading) return;
  if (head.moving) {
    const auto pose_sigma =
        control::poseDepthSigmaMm(context_, head.exposure_angles, faces, head.exposure_sigma_deg);
    if (!pose_sigma || *pose_sigma > kMostMovingDepthShare * reading->depth_mm) return;
    if (!readings_.empty() && !readings_.back().moving) return;  // one at rest already
    reading->sigma_mm = std::hypot(reading->sigma_mm, *pose_sigma);
  } else if (!readings_.empty() && readings_.back().moving) {
    readings_.clear();
  }
  depth_ = reading;
  readings_.push_back({reading->depth_mm, reading->sigma_mm, head.moving});
  if (readings_.size() > kDepthAverage) readings_.erase(readings_.begin());
  depth_mean_mm_ = meanDepth(readings_);
  std::lock_guard lock(status_mutex_);
  history_.push_back({time_s, *depth_mean_mm_, reading->sigma_mm, reading->seed_depth_mm});
  while (history_.size() > static_cast<std::size_t>(std::max(1, config_.control.depth_history))) {
    history_.pop_front();
  }
}

// While the fixation holds, the mean of its readings: the jitter averages out. Readings at rest
// share one sigma and take the plain mean; moving ones are weighted by their own.
double LoopCycle::meanDepth(const std::vector<DepthReadingSample>& readings) {
  if (!readings.back().moving) {
    double sum = 0;
    for (const auto& r : readings) sum += r.depth_mm;
    return sum / static_cast<double>(readings.size());
  }
  double weighted = 0, weights = 0;
  for (const auto& r : readings) {
    const double w = 1.0 / std::max(1e-6, r.sigma_mm * r.sigma_mm);
    weighted += w * r.depth_mm;
    weights += w;
  }
  return weighted / weights;
}

void LoopCycle::updateTarget(const vision::StereoFaces& faces) {
  if (faces.eyes[0] || faces.eyes[1]) {
    missing_frames_ = 0;
    had_target_ = true;
    target_ = "tracking";
  } else if (++missing_frames_ >= config_.control.lost_after_frames) {
    target_ = had_target_ ? "lost" : "searching";
  }
}

// A camera is the learner's while nobody else gave its latency (configured, measured by the
// timing procedure) and its frames' timing is in doubt (not the simulator's exact stamps); a
// value it learnt is applied, and offered again if cleared. Not in manual mode: the timing
// procedure steps the eyes there, timing them against the latency it found in place.
void LoopCycle::learnLatency(const rig::StereoFrame& frame) {
  const rig::StereoCameraStatus cameras = rig_.cameras().status();
  const std::array<const rig::CameraState*, 2> state{&cameras.left, &cameras.right};
  const std::array<const rig::Frame*, 2> eyes{&frame.left, &frame.right};
  latency_.observe(frame, {state[0]->latency_s.value_or(0.0), state[1]->latency_s.value_or(0.0)});
  for (int eye = 0; eye < 2; ++eye) {
    const rig::CameraState& c = *state[eye];
    const std::optional<double> applied = latency_.learning(eye).applied_s;
    const bool ours = eyes[eye]->timestamp_source != rig::TimestampSource::Simulated &&
                      (c.latency_origin == rig::LatencyOrigin::Unknown ||
                       (applied && c.latency_origin == rig::LatencyOrigin::Measured && c.latency_s &&
                        std::abs(*c.latency_s - *applied) < 1e-9));
    if (!ours && applied) latency_.released(eye);
    latency_ours_[eye] = ours;
    latency_checked_[eye] = !ours && c.latency_origin == rig::LatencyOrigin::Configured;
    if (latency_checked_[eye] && checkConfiguredLatency(eye, c) &&
        controller_->name() != "manual") {
      replaceConfiguredLatency(eye, c, *eyes[eye]);
    }
    timing_uncertainty_s_[eye] = doubtedUncertainty(eye, *eyes[eye]);
    if (!ours || controller_->name() == "manual") continue;
    if (const std::optional<double> learnt = latency_.takeUpdate(eye)) {
      rig_.cameras().setLatencyS(eye, *learnt);
      log::info("loop", std::string(eye == 0 ? "left" : "right") + " camera's latency learnt from " +
                            std::to_string(latency_.learning(eye).consensus->agreeing) + " moves: " +
                            std::to_string(static_cast<int>(std::lround(1000 * *learnt))) + " ms");
    }
  }
  newest_earliest_exposure_s_ = std::min(frame.left.timestamp_s - timing_uncertainty_s_[0],
                                         frame.right.timestamp_s - timing_uncertainty_s_[1]);
}

// A configured latency is believed once the moves bear it out (five agree on a window it lies
// within). Until then a frame may have been exposed anywhere an unknown latency would allow:
// told 40 ms on a camera 100 ms late with arrival stamps, the head took stale frames for fresh
// ones and hunted, its moves too quick for any to be timed, and nothing could contradict the
// value. Doubted, it fixates as an unconfigured head does, the moves are timed, and a wrong value
// is replaced (replaceConfiguredLatency). The simulator's exposure stamps leave nothing to doubt.
double LoopCycle::doubtedUncertainty(int eye, const rig::Frame& frame) const {
  if (!latency_checked_[eye] || latency_confirmed_[eye]) return frame.timing_uncertainty_s;
  return std::max(frame.timing_uncertainty_s,
                  rig::unknownLatencyUncertaintyS(frame.timestamp_source));
}

// A latency somebody configured is not the learner's to set, but the head's moves still time
// the camera: when enough of them agree on a window the configured value lies well outside, the
// status and the log say so, naming the key, and the moves' value replaces it
// (replaceConfiguredLatency); when they agree on one it lies within, it is confirmed
// (doubtedUncertainty). True when it is contradicted.
bool LoopCycle::checkConfiguredLatency(int eye, const rig::CameraState& camera) {
  const std::optional<LatencyConsensus> consensus = latency_.learning(eye).consensus;
  const bool contradicted =
      consensus && camera.latency_s && consensus->agreeing >= kCheckAgreeingMoves &&
      (*camera.latency_s > consensus->latency_s + kCheckMarginS ||
       *camera.latency_s < consensus->low_s - kCheckMarginS);
  latency_contradicted_[eye] = contradicted;
  if (!contradicted && consensus && consensus->agreeing >= kCheckAgreeingMoves) {
    latency_confirmed_[eye] = true;
  }
  if (!contradicted || latency_warned_[eye]) return contradicted;
  latency_warned_[eye] = true;
  const auto ms = [](double s) { return std::to_string(static_cast<int>(std::lround(1000 * s))); };
  const std::string side = eye == 0 ? "left" : "right";
  log::warn("loop", "cameras.latency_ms (" + side + ": " + ms(*camera.latency_s) + " ms) is not what " +
                        std::to_string(consensus->agreeing) + " of the head's moves say: the " +
                        side + " camera's frames show them " + ms(consensus->low_s) + " to " +
                        ms(consensus->latency_s) + " ms after its stamps; set it so, or leave it out " +
                        "and the loop learns it");
  return true;
}

// A configured latency the moves contradict is replaced by theirs, which the learner then owns
// and keeps refining, as if none had been configured: a head whose camera is not what its
// configuration says (told 150 ms on a camera that stamps its exposure, every frame taken while
// moving was placed 150 ms early and pursuit lost the face: 169 px RMS on the 100 mm/s
// figure-eight) works on what it measures. The simulator's own stamps are its exposures, and
// nothing beyond them is learnt: the value goes to none. The status keeps the configured value.
void LoopCycle::replaceConfiguredLatency(int eye, const rig::CameraState& camera,
                                         const rig::Frame& frame) {
  if (replaced_configured_s_[eye] || !camera.latency_s) return;
  const std::optional<double> learnt =
      frame.timestamp_source == rig::TimestampSource::Simulated ? std::optional<double>(0.0)
                                                                 : latency_.takeUpdate(eye);
  if (!learnt) return;
  replaced_configured_s_[eye] = *camera.latency_s;
  rig_.cameras().setLatencyS(eye, *learnt);
  log::warn("loop", std::string(eye == 0 ? "left" : "right") + " camera: " +
                        std::to_string(static_cast<int>(std::lround(1000 * *learnt))) +
                        " ms, as its moves say, replaces the configured " +
                        std::to_string(static_cast<int>(std::lround(1000 * *camera.latency_s))) +
                        " ms (cameras.latency_ms)");
}

// When each eye's frame was exposed. A camera whose latency this loop learnt subtracted the top
// of what its moves allow (too long is the safe side when asking whether the horns had
// arrived); the exposure may be as late as the bottom of it, so the window spans both. Its
// centre is the best guess: placed at the top, a frame from after a step was seen as before
// it (a learnt 194 ms against 150 ms).
std::array<rig::ExposureEstimate, 2> LoopCycle::exposureWindows(const rig::StereoFrame& frame) const {
  std::array<rig::ExposureEstimate, 2> window{
      {{frame.left.timestamp_s, timing_uncertainty_s_[0]},
       {frame.right.timestamp_s, timing_uncertainty_s_[1]}}};
  for (int eye = 0; eye < 2; ++eye) {
    if (!latency_ours_[eye]) continue;
    const std::optional<double> spread = latency_.learning(eye).spreadS();
    if (!spread) continue;
    window[eye].timestamp_s += 0.5 * *spread;
    window[eye].uncertainty_s += 0.5 * *spread;
  }
  return window;
}

// Each eye's exposure window for this frame, narrowed by the image where the frame was taken
// while moving within a learnt latency's window (exposure_resolver.hpp), and when it was
// exposed. Every frame passes through: one whose view comes out known is the next ones'
// reference.
void LoopCycle::resolveExposures(const rig::StereoFrame& frame, bool moving) {
  windows_ = exposureWindows(frame);
  const std::array<const rig::Frame*, 2> eyes{&frame.left, &frame.right};
  windows_narrowed_ = windows_verified_ = true;
  dated_exposure_s_ = std::numeric_limits<double>::infinity();
  for (int eye = 0; eye < 2; ++eye) {
    const bool learnt = latency_ours_[eye] && latency_.learning(eye).spreadS().has_value();
    const geometry::Eye side = eye == 0 ? geometry::Eye::Left : geometry::Eye::Right;
    const ResolvedExposure resolved =
        resolver_.resolve(eye, *eyes[eye], windows_[eye], learnt, moving, settle_,
                          config_.servos, context_.camera(side).fx());
    windows_[eye] = resolved.estimate;
    windows_narrowed_ = windows_narrowed_ && resolved.narrowed;
    windows_verified_ = windows_verified_ && resolved.verified;
    // A measurement is dated where the images agree this camera's frames are exposed; until
    // they do, at the stamp as corrected (the top of the learnt latency).
    dated_exposure_s_ =
        std::min(dated_exposure_s_, resolved.dated_s.value_or(eyes[eye]->timestamp_s));
  }
  if (moving && windows_narrowed_) ++timed_by_image_;
}

// Where the head looked from when the frame was exposed: the settle model's prediction, with
// the timing's and the model's uncertainty (frame_timing.hpp). A frame exposed before the last
// command (a camera's latency) is placed where the head rested then. A window the image
// narrowed is placed against the moves as they showed, so the model's timing jitter is not
// added again; where both eyes' own images showed the views where the model puts them, no
// horn lagged the model either, and its allowance for one slower than configured goes.
ExposurePose LoopCycle::poseAt() const {
  FrameMotion motion =
      frameMotion(settle_,
                  exposureOf(windows_[0].timestamp_s, windows_[0].uncertainty_s,
                             windows_[1].timestamp_s, windows_[1].uncertainty_s),
                  windows_narrowed_ ? 0.0 : control::SettleModel::kTimingJitterS);
  if (windows_verified_) motion.model_error_qus = {};
  return exposurePose(context_, motion);
}

// A frame taken while the horns moved is measured and controlled from only when its pose is
// certain: each camera's exposure is known to within a few milliseconds (its own stamp, the
// simulator's or the driver's, with a latency nobody doubts) or within a window this loop
// measured (the latency learnt from its moves, exposureWindows). Arrival stamps with a latency
// only told are not: such a head at 150 ms failed to converge. The pulses must be the loop's
// own (no read-back under way, no second half of a decisive move to send first), and every
// joint placed to within the controller's share of the convergence tolerance, so that the
// pose's error cannot turn into a move of its own. Everything else waits for rest.
bool LoopCycle::poseCertain(const rig::StereoFrame& frame, const ExposurePose& pose,
                            bool return_pending_allowed) const {
  const std::array<const rig::Frame*, 2> eyes{&frame.left, &frame.right};
  for (int eye = 0; eye < 2; ++eye) {
    const rig::Frame& f = *eyes[eye];
    if (timing_uncertainty_s_[eye] >= kUncertainTimingS) return false;
    const bool stamps_exposure = f.timestamp_source == rig::TimestampSource::Simulated ||
                                 f.timestamp_source == rig::TimestampSource::Driver;
    const bool window_measured = latency_ours_[eye] && latency_.learning(eye).spreadS();
    if (latency_ours_[eye] ? !window_measured : !stamps_exposure) return false;
  }
  const control::MovingFrames wanted = controller_->movingFrames();
  if (readback_.confirming() ||
      (pending_return_ && !return_pending_allowed && !wanted.before_return)) {
    return false;
  }
  constexpr double kDegPerRad = 180.0 / M_PI;
  const double px_per_deg = std::max(context_.camera(geometry::Eye::Left).fx(),
                                     context_.camera(geometry::Eye::Right).fx()) /
                            kDegPerRad;
  const double largest_deg = *std::max_element(pose.sigma_deg.begin(), pose.sigma_deg.end());
  const double share = wanted.sigma_share_of_tolerance;
  return largest_deg * px_per_deg <= share * config_.control.converge_tolerance_px;
}

// Every horn is modelled on its target at the exposure (not merely on its way).
bool LoopCycle::atTargets(double exposure_s) const {
  for (Joint joint : kAllJoints) {
    const int i = static_cast<int>(joint);
    if (std::abs(settle_.positionAt(joint, exposure_s) - targets_[i]) >= 0.5) return false;
  }
  return true;
}

// The second half of a decisive move (move_planner.hpp): it completes the same move, so the
// faces still go where apply() said.
void LoopCycle::sendReturn() {
  const rig::JointPositions back = *pending_return_;
  pending_return_.reset();
  const auto expected = still_expected_;
  send(back);
  still_expected_ = expected;
}

void LoopCycle::process(const rig::StereoFrame& frame) {
  ++received_;
  learnLatency(frame);
  const double exposure = std::min(frame.left.timestamp_s, frame.right.timestamp_s);
  if (last_frame_time_ >= 0 && exposure > last_frame_time_) {
    const double hz = 1.0 / (exposure - last_frame_time_);
    loop_hz_ = loop_hz_ > 0 ? 0.9 * loop_hz_ + 0.1 * hz : hz;
  }
  last_frame_time_ = exposure;
  const double next_exposure = exposure + 1.0 / config_.cameras.fps;
  if (auto actual = readback_.update(rig_.servos(), targets_, settle_.settledAt(exposure),
                                     settle_.settledAt(next_exposure))) {
    adopt(*actual);
  }
  // Frames exposed while the horns may still move show the head somewhere it is not
  // commanded to be, and until the pulses are read back it may not be where it was sent.
  // A frame whose timing is uncertain may have been exposed as early as its uncertainty says:
  // it counts as still only if even then the horns had arrived. (The image's own check below
  // cannot tell a small move's stale frames from fresh ones: both stand still. Taken at their
  // stamp, a head 150 ms late behind its stamps made 17 qus tilt steps on frames from before
  // the last one and hunted for 25 s.) A moving frame whose pose is certain is measured
  // against the predicted angles; the others are streamed, not controlled from.
  const double timing_uncertainty =
      std::max(timing_uncertainty_s_[0], timing_uncertainty_s_[1]);
  const bool at_rest = settle_.settledAt(exposure - timing_uncertainty) && !readback_.confirming();
  resolveExposures(frame, !at_rest);
  ExposurePose pose;
  if (!at_rest) {
    pose = poseAt();
    // The model may call a frame still whose earliest exposure it does not (the stereo pair's
    // skew): it is still not at rest.
    pose.moving = true;
    // The second half of a decisive move goes as soon as the horns stand at its via for
    // certain (even a horn slower than configured would be there), not a settle margin later;
    // the frame, exposed at the via, is then measured like any other taken while moving.
    if (pending_return_ && poseCertain(frame, pose, true) && atTargets(exposure)) sendReturn();
    if (!poseCertain(frame, pose)) {
      ++skipped_;
      publish(frame, exposure, false, true);
      return;
    }
  }
  if (at_rest && pending_return_) {
    sendReturn();
    publish(frame, exposure, false, true);
    return;
  }
  const vision::StereoFaces faces = finder_.find(frame, at_rest);
  if (faces.pair_refused) ++pairs_refused_;
  if (at_rest && still_check_ && !stillConfirmed(exposure, faces)) {
    ++skipped_;
    ++still_checks_;
    publish(frame, exposure, false, true);
    return;
  }
  ++processed_;
  ++frame_;  // the contract's `frame`: stereo frames measured, so "three new frames" are three
  if (!at_rest) ++moving_;
  detect_ms_ = faces.detect_ms;
  for (int eye = 0; eye < 2; ++eye) faces_[eye] = toFaceBox(faces.eyes[eye]);
  updateTarget(faces);
  control::HeadState head{angles(), rig_.clock().now(), depth_mean_mm_};
  head.exposure_s = dated_exposure_s_;
  if (!at_rest) {
    head.exposure_angles = pose.angles;
    head.exposure_sigma_deg = pose.sigma_deg;
    head.moving = true;
  }
  measureDepth(faces, head, dated_exposure_s_);
  head.depth_mm = depth_mean_mm_;
  // The contract's convergence: both eyes within tolerance with the servos no longer moving.
  converged_ = at_rest &&
               control::facesOnTarget(faces, context_.cameras, config_.control.converge_tolerance_px);
  // Only a controller that reads the images gets them (the search's grey images, not a copy).
  const auto command = controller_->wantsImages()
                           ? controller_->updateWithImages(faces, head,
                                                           {{finder_.gray(0), finder_.gray(1)}})
                           : controller_->update(faces, head);
  if (command) apply(*command, faces, head.exposure_angles);
  const double commanded_s = rig_.clock().now();
  latency_ms_ = 1000.0 * std::max(0.0, commanded_s - frame.left.timestamp_s);
  command_latency_ms_ =
      1000.0 * std::max(0.0, commanded_s - std::max(frame.left.arrival_s, frame.right.arrival_s));
  {
    std::lock_guard lock(status_mutex_);
    status_.match_score = faces.match_score;
    status_.pair_likeness = faces.pair_likeness;
  }
  publish(frame, exposure, true, !at_rest);
}

bool LoopCycle::stillConfirmed(double exposure_s, const vision::StereoFaces& faces) {
  // Cameras that stamp their exposure (or whose latency is known) say when a frame was taken,
  // and the settle model alone decides. Without that, a frame the model calls at rest may
  // have been exposed while the horns still moved, a latency later than its stamp says: the
  // image decides then, the faces standing still from one frame to the next.
  constexpr double kStillPx = 1.0;  // the refined face centre's jitter is a few tenths
  // A face that keeps moving by itself (a person, a video) is acted on anyway after this long,
  // which covers the longest latency a camera is likely to hide (a 250 ms one was tested).
  constexpr double kMostHoldS = 0.35;
  const double uncertainty =
      std::max(timing_uncertainty_s_[0], timing_uncertainty_s_[1]);
  if (uncertainty < kUncertainTimingS) {
    still_check_ = false;
    return true;
  }
  std::array<std::optional<cv::Point2d>, 2> now;
  bool any = false, same = true, arrived = true;
  for (int eye = 0; eye < 2; ++eye) {
    if (faces.eyes[eye]) {
      now[eye] = faces.eyes[eye]->centre;
      any = true;
    }
    if (now[eye].has_value() != still_reference_[eye].has_value()) same = false;
    if (now[eye] && still_reference_[eye] && cv::norm(*now[eye] - *still_reference_[eye]) > kStillPx) {
      same = false;
    }
    // A move that shifts the face by pixels shows in the image: until the face stands near
    // where it puts it, the still frames may be from before the move.
    if (now[eye] && still_expected_[eye] && still_shift_px_[eye] >= 3.0 &&
        cv::norm(*now[eye] - *still_expected_[eye]) > std::max(2.0, 0.25 * still_shift_px_[eye])) {
      arrived = false;
    }
  }
  still_reference_ = now;
  if (still_looks_++ == 0) still_since_s_ = exposure_s;
  if (!any || (same && arrived && still_looks_ > 1) || exposure_s - still_since_s_ > kMostHoldS) {
    still_check_ = false;
    return true;
  }
  return false;
}

void LoopCycle::noFrame() {
  std::lock_guard lock(status_mutex_);
  status_.cameras = rig_.cameras().status();
  status_.servo_controller = rig_.servos().status();
}

// `processed`: measured and controlled from; `settling`: exposed before the horns settled
// (skipped, or measured while moving).
void LoopCycle::publish(const rig::StereoFrame& frame, double time_s, bool processed,
                        bool settling) {
  Annotations annotations;
  annotations.frame = frame_;
  annotations.faces = faces_;
  annotations.depth_mm = depth_mean_mm_;
  if (depth_) annotations.depth_sigma_mm = depth_->sigma_mm;
  annotations.converged = converged_ && processed;
  annotations.mode = controller_->name();
  annotations.processed = processed;
  annotations.targets_qus = targets_;
  // Physical angles through the calibration in use, as the depth is measured: a replay
  // compares its own decisions against these, so they must mean what the loop meant.
  for (Joint joint : kAllJoints) {
    annotations.predicted_deg[static_cast<int>(joint)] =
        context_.angleOf(joint, settle_.positionAt(joint, time_s));
  }
  LoopStatus s;
  s.mode = controller_->name();
  s.converged = converged_;
  s.frame = frame_;
  s.loop_hz = loop_hz_;
  s.depth_mm = depth_mean_mm_;
  if (depth_) {
    s.depth_sigma_mm = depth_->sigma_mm;
    s.seed_depth_mm = depth_->seed_depth_mm;
    s.fixation_mm = depth_->point_mm;
  }
  for (Joint joint : kAllJoints) {
    const int i = static_cast<int>(joint);
    s.servos[i] = joints_[i];
    s.servos[i].position_qus = targets_[i];
    s.servos[i].angle_deg = geometry::positionToAngle(config_.servos.joint(joint), targets_[i]);
    s.servos[i].calibrated_angle_deg = context_.angleOf(joint, targets_[i]);
  }
  s.faces = faces_;
  s.target = target_;
  s.settling = settling;
  s.latency_ms = latency_ms_;
  s.command_latency_ms = command_latency_ms_;
  s.detect_ms = detect_ms_;
  s.frames_skipped_settling = skipped_;
  s.frames_still_check = still_checks_;
  s.frames_processed = processed_;
  s.frames_moving = moving_;
  s.frames_timed_by_image = timed_by_image_;
  s.frames_received = received_;
  s.pairs_refused = pairs_refused_;
  s.fixations = fixations_;
  s.last_command = last_command_;
  s.last_command_s = last_command_s_;
  s.cameras = rig_.cameras().status();
  for (int eye = 0; eye < 2; ++eye) {
    const EyeLatencyLearning learning = latency_.learning(eye);
    LatencyLearningStatus& l = s.latency_learning[eye];
    l.learning = latency_ours_[eye];
    l.checking = latency_checked_[eye];
    l.contradicted = latency_contradicted_[eye] || replaced_configured_s_[eye].has_value();
    l.confirmed = latency_checked_[eye] && latency_confirmed_[eye];
    if (replaced_configured_s_[eye]) l.replaced_configured_ms = 1000.0 * *replaced_configured_s_[eye];
    l.moves = learning.moves;
    if (learning.consensus) {
      l.agreeing = learning.consensus->agreeing;
      l.low_ms = 1000.0 * learning.consensus->low_s;
      l.high_ms = 1000.0 * learning.consensus->latency_s;
    }
    if (learning.applied_s) l.applied_ms = 1000.0 * *learning.applied_s;
  }
  s.frames_dropped = s.cameras.left.dropped + s.cameras.right.dropped;
  s.servo_controller = rig_.servos().status();
  s.stored_limits = readback_.limits();
  {
    std::lock_guard lock(status_mutex_);
    s.match_score = status_.match_score;
    s.pair_likeness = status_.pair_likeness;
    status_ = std::move(s);
  }
  if (sink_) sink_->publish(frame, annotations);
}

LoopStatus LoopCycle::status() const {
  std::lock_guard lock(status_mutex_);
  return status_;
}

std::vector<DepthSample> LoopCycle::depthHistory() const {
  std::lock_guard lock(status_mutex_);
  return {history_.begin(), history_.end()};
}

}  // namespace vergence::loop

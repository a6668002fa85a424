// Pursuit: a filtered 3D track of the face, commands aimed ahead, Hering's split.
#include "vergence/control/pursuit_controller.hpp"

#include <algorithm>
#include <cmath>

#include "vergence/control/joint_angles.hpp"
#include "vergence/control/aim.hpp"
#include "vergence/control/settle_model.hpp"
#include "vergence/geometry/triangulation.hpp"

namespace vergence::control {

namespace {

constexpr double kRadPerDeg = M_PI / 180.0;

}  // namespace

PursuitController::PursuitController(const ControlContext& context)
    : context_(context), acquisition_(context), fixer_(context) {}

void PursuitController::setContext(const ControlContext& context) {
  context_ = context;
  acquisition_.setContext(context);
  fixer_.setContext(context);
}

void PursuitController::reset() {
  acquisition_.reset();
  fixer_.reset();
  filter_.reset();
  recent_.clear();
  rhythm_.reset();
  lead_.reset();
  pursuing_ = false;
}

std::optional<PursuitController::Measurement> PursuitController::measure(
    const vision::StereoFaces& faces, const HeadState& head) const {
  if (!faces.both()) return std::nullopt;
  const geometry::CameraModel& left = context_.camera(geometry::Eye::Left);
  const geometry::CameraModel& right = context_.camera(geometry::Eye::Right);
  // Seen from where the joints were when the frame was exposed, not where they are sent now.
  const auto hit = geometry::triangulateRays(context_.head, head.exposure_angles,
                                             left.pixelToRay(faces.eyes[0]->centre),
                                             right.pixelToRay(faces.eyes[1]->centre));
  if (!hit) return std::nullopt;
  const double range = cv::norm(hit->point_mm);
  if (!std::isfinite(range)) return std::nullopt;  // a wild centre must not poison the track
  const double pixel = kFaceCentreSigmaPx / std::min(left.fx(), right.fx());
  const auto& sigma = head.exposure_sigma_deg;
  const double pan = sigma[0] * kRadPerDeg, tilt = sigma[1] * kRadPerDeg;
  const double l = sigma[2] * kRadPerDeg, r = sigma[3] * kRadPerDeg;
  // Across the line of sight the point follows the mean of the eyes' rays and the whole neck;
  // along it, the difference of the rays, by range^2 / baseline per radian of vergence.
  const double lateral = std::sqrt(pixel * pixel / 2 + pan * pan + tilt * tilt + (l * l + r * r) / 4);
  const double vergence = std::sqrt(2 * pixel * pixel + l * l + r * r);
  const double baseline = std::max(1.0, context_.head.baselineMm());
  return Measurement{hit->point_mm,
                     TargetFilter::pointCovariance(hit->point_mm, range * lateral,
                                                   range * range / baseline * vergence)};
}

void PursuitController::updatePursuing(double time_s) {
  if (!filter_.initialised()) {
    recent_.clear();
    pursuing_ = false;
    return;
  }
  recent_.push_back({time_s, filter_.position(), filter_.positionCovarianceAt(time_s)});
  // Keep the newest point at least a window old, and what came after it.
  while (recent_.size() > 2 && time_s - recent_[1].time_s >= kMotionWindowS) recent_.pop_front();
  const TrackPoint& then = recent_.front();
  const double elapsed = time_s - then.time_s;
  if (elapsed < kMotionWindowS) return;  // too short a track to tell: as it was
  const cv::Vec3d moved = filter_.position() - then.position_mm;
  const double speed = cv::norm(moved) / elapsed;
  // The two ends' covariances summed: they are correlated, so this errs towards "still".
  const cv::Matx33d covariance = then.covariance + recent_.back().covariance;
  const double distance2 = (moved.t() * covariance.inv(cv::DECOMP_SVD) * moved)(0);
  const double significance = std::isfinite(distance2) ? std::sqrt(std::max(0.0, distance2)) : 0;
  pursuing_ = pursuing_ ? speed >= kStopSpeedMmS && significance >= kStopSignificance
                        : speed >= kStartSpeedMmS && significance >= kStartSignificance;
}

double PursuitController::travelS(const geometry::HeadAngles& from,
                                  const geometry::HeadAngles& to) const {
  double slowest = 0;
  for (Joint joint : kAllJoints) {
    const double qus = std::abs(jointAngle(to, joint) - jointAngle(from, joint)) * context_.qusPerDegree(joint);
    if (!std::isfinite(qus)) continue;
    slowest = std::max(slowest, SettleModel::travelTimeS(context_.servos.joint(joint), qus));
  }
  return slowest;
}

geometry::HeadAngles PursuitController::worthMoving(const geometry::HeadAngles& wanted,
                                                    const geometry::HeadAngles& current) const {
  const double fx = std::max(context_.camera(geometry::Eye::Left).fx(),
                             context_.camera(geometry::Eye::Right).fx());
  geometry::HeadAngles out = wanted;
  for (Joint joint : kAllJoints) {
    const double shift_px = std::abs(jointAngle(wanted, joint) - jointAngle(current, joint)) * kRadPerDeg * fx;
    const bool eye = joint == Joint::Left || joint == Joint::Right;
    if (shift_px < (eye ? kWorthMovingEyePx : kWorthMovingNeckPx)) {
      jointAngle(out, joint) = jointAngle(current, joint);
    }
  }
  return out;
}

std::optional<ControlCommand> PursuitController::pursue(const HeadState& head) {
  // The frame reached us this long after its exposure: the camera's latency (what the loop
  // knows of it: an unknown one, stamped on arrival, reads as none) and the search's time.
  const double latency = std::max(0.0, head.time_s - head.exposure_s);
  // Ahead along the track's velocity by as much of the lead as the track has borne out
  // (lead_check.hpp): all of it with frames every period, less when frames far apart give a
  // velocity that turns over within the lead.
  const cv::Vec3d gain = lead_.gain();
  const auto leadTo = [&](double delay_s) {
    return filter_.positionAt(head.exposure_s + delay_s) - filter_.position();
  };
  const auto aimAfter = [&](double delay_s) {
    return aimAt(context_, filter_.position() + gain.mul(leadTo(delay_s)), head.angles);
  };
  // How far the joints go decides when they get there; the face's motion over that travel
  // is small against the move, so one guess (aimed at the face now) is enough.
  const auto now = aimAfter(latency);
  if (!now) return std::nullopt;
  const double effect = latency + travelS(head.angles, *now);
  // Until a cycle was seen, the loop waits for the horns to settle before the next frame; at a
  // pursuit's start, a longer cycle (the fixation's) is cut to that.
  const double settled = effect + context_.control.settle_margin_s;
  if (onset_) {
    onset_ = false;
    rhythm_.limitCycle(settled);
  }
  const double delay = rhythm_.aimDelayS(effect, settled);
  const auto wanted = aimAfter(delay);
  if (!wanted) return std::nullopt;
  lead_.aimed(filter_.time(), filter_.position(), head.exposure_s + delay, leadTo(delay));
  ControlCommand command;
  command.angles = worthMoving(*wanted, head.angles);
  command.reason = "pursue";
  // Every joint moves in steps of any size worth making (worthMoving): the neck's horn lags
  // its pulse by the same on the way, and the planner brings an eye's small change in from
  // below.
  command.policy.fill(MovePolicy::SendAsIs);
  const geometry::HeadAngles& a = command.angles;
  if (a.pan_deg == head.angles.pan_deg && a.tilt_deg == head.angles.tilt_deg &&
      a.left_deg == head.angles.left_deg && a.right_deg == head.angles.right_deg) {
    return std::nullopt;
  }
  return command;
}

std::optional<ControlCommand> PursuitController::fixate(const vision::StereoFaces& faces,
                                                        const HeadState& head) {
  if (facesOnTarget(faces, context_.cameras, context_.control.converge_tolerance_px)) {
    return std::nullopt;
  }
  // Geometric's fixation, from where the joints were when the face was seen.
  HeadState seen = head;
  seen.angles = head.exposure_angles;
  std::optional<ControlCommand> command = fixer_.fixation(faces, seen);
  // When it turns the neck, the neck must get there: the fixation keeps pan only below its
  // deadband, so the eyes were given nothing, and a reversal of just the deadband, which the
  // planner swallows under HoldIfSmall, left the head 2.7 px off for good (the depth
  // protocol's 50 cm, from 80).
  if (command && command->angles.pan_deg != seen.angles.pan_deg) {
    command->policy[static_cast<int>(Joint::Pan)] = MovePolicy::Decisive;
  }
  return command;
}

std::optional<ControlCommand> PursuitController::update(const vision::StereoFaces& faces,
                                                        const HeadState& head) {
  rhythm_.observe(head.exposure_s);
  std::optional<ControlCommand> command;
  if (!faces.both()) {
    // Forgotten only on a frame that shows no face: the frames between two measured ones may
    // be skipped for longer than this (a camera 150 ms late, its latency learnt, measures one
    // frame in 0.57 s), and a face seen again after such a gap is the filter's gate to judge,
    // whose prediction has grown uncertain with the gap (it starts afresh when the face is
    // elsewhere). Forgetting on the gap itself restarted the track on every frame there: no
    // velocity, never a pursuit.
    if (filter_.initialised() && head.exposure_s - last_seen_s_ > kForgetAfterS) {
      filter_.reset();
      recent_.clear();
      lead_.reset();
      pursuing_ = false;
    }
    command = acquisition_.update(faces, head);
  } else {
    acquisition_.found();
    if (const auto seen = measure(faces, head)) {
      if (filter_.update(head.exposure_s, seen->point_mm, seen->covariance)) {
        last_seen_s_ = head.exposure_s;
        lead_.measured(filter_.time(), filter_.position());
      }
    }
    const bool was_pursuing = pursuing_;
    updatePursuing(head.exposure_s);
    // A pursuit begins. The fixation's cycle (a decisive move's two halves, each waited out
    // for a frame at rest) is not the pursuit's, whose single moves the loop waits out for at
    // most their travel and the settle margin: aimed by it, the first pursuit commands on a
    // camera with a learnt latency looked 0.4 to 0.5 s ahead and lost the face. What the lead
    // check saw before (an approach's apparent motion, an earlier pursuit) is not this motion.
    if (pursuing_ && !was_pursuing) {
      onset_ = true;
      lead_.reset();
    }
    command = pursuing_ ? pursue(head) : fixate(faces, head);
  }
  if (command) rhythm_.commanded();
  return command;
}

}  // namespace vergence::control

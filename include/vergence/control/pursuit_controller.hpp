// Pursuit (issue 11): follow a moving face smoothly. Each frame's face is triangulated from
// where the joints were when it was exposed and fed to a constant-velocity Kalman filter, each
// measurement weighted by its own uncertainty (pixels, and the joints' one-sigma on a frame
// taken while they moved). The command aims at where the face will be while the gaze it sets
// is seen (latency, travel, and the loop's cycle: command_rhythm.hpp), by as much of that lead
// as the track has borne out (lead_check.hpp: frames far apart, on cameras whose timing is
// learnt, give a velocity that does not hold over a lead as long), split as Hering's law
// has it: pan and tilt carry the conjugate part (the head turns to the face), the eyes only the
// vergence, symmetric about it. A face that does not move is fixated as geometric mode does
// (the same decisive moves, so the same depth); searching is the shared acquisition's.
#pragma once

#include <deque>

#include "vergence/control/acquisition.hpp"
#include "vergence/control/command_rhythm.hpp"
#include "vergence/control/controller.hpp"
#include "vergence/control/geometric_controller.hpp"
#include "vergence/control/lead_check.hpp"
#include "vergence/control/target_filter.hpp"

namespace vergence::control {

class PursuitController final : public Controller {
 public:
  // Whether the face moves at all is told by where the track was this long ago: the filter's
  // velocity, which allows the face a person's acceleration, is uncertain by some 40 mm/s at
  // 15 commands a second and cannot tell 100 mm/s from none; its position moved over a
  // quarter of a second can.
  static constexpr double kMotionWindowS = 0.25;
  // The face counts as moving from this speed on, when its displacement is this many sigmas,
  // and as still again below the lower pair: a person standing still sways by a few mm/s.
  static constexpr double kStartSpeedMmS = 20;
  static constexpr double kStartSignificance = 4;
  static constexpr double kStopSpeedMmS = 10;
  static constexpr double kStopSignificance = 2;
  // The detector's refined face centre jitters by a few tenths of a pixel.
  static constexpr double kFaceCentreSigmaPx = 0.5;
  // A joint whose change would shift the image by less than this is left where it is: half a
  // pixel for the neck, whose moves are one command each; a pixel for an eye, whose move may
  // be two (the planner's approach from below) and cost the loop a cycle in which the neck
  // waits (at 0.5 px the 300 mm/s figure-eight lost 2 px RMS to them; held below the
  // deadband, 2.6 px, the eyes stayed converged as they were when the pursuit began).
  static constexpr double kWorthMovingNeckPx = 0.5;
  static constexpr double kWorthMovingEyePx = 1.0;
  // A frame without a face this long after the last that showed it forgets the track (the
  // next face starts a new one).
  static constexpr double kForgetAfterS = 0.5;

  explicit PursuitController(const ControlContext& context);
  std::string name() const override { return "pursuit"; }
  std::optional<ControlCommand> update(const vision::StereoFaces& faces,
                                       const HeadState& head) override;
  void reset() override;
  void setContext(const ControlContext& context) override;
  // While pursuing, a moving frame's pose is one measurement among many in the filter,
  // weighted by its sigma (measure()), and the aim is absolute, so neither a pose known to a
  // few pixels nor a via on the way spoils it: on cameras 50-150 ms late whose latency is
  // learnt, taking them halved the figure-eight's error (README). A still face is fixated from
  // one frame, as geometric mode does, and takes the loop's default.
  static constexpr double kPursuingMovingSigmaShare = 4.0;
  MovingFrames movingFrames() const override {
    if (!pursuing_) return {};
    return {kPursuingMovingSigmaShare, true};
  }

  // For tests and the status: the face's tracks and whether it is being pursued.
  const TargetFilter& filter() const { return filter_; }
  bool pursuing() const { return pursuing_; }

  // The face point seen on this frame (base frame, mm) with its covariance; nullopt when the
  // rays do not meet ahead.
  struct Measurement {
    cv::Vec3d point_mm;
    cv::Matx33d covariance;
  };
  std::optional<Measurement> measure(const vision::StereoFaces& faces, const HeadState& head) const;

 private:
  void updatePursuing(double time_s);
  std::optional<ControlCommand> pursue(const HeadState& head);
  std::optional<ControlCommand> fixate(const vision::StereoFaces& faces, const HeadState& head);
  // Seconds for the slowest joint to get from `from` to `to` under its limits.
  double travelS(const geometry::HeadAngles& from, const geometry::HeadAngles& to) const;
  // `wanted`, with each joint not worth moving kept at `current`.
  geometry::HeadAngles worthMoving(const geometry::HeadAngles& wanted,
                                   const geometry::HeadAngles& current) const;

  ControlContext context_;
  Acquisition acquisition_;
  GeometricController fixer_;  // the fixation of a still face
  TargetFilter filter_;
  // The track's recent positions (time, position, covariance), for whether the face moves.
  struct TrackPoint {
    double time_s;
    cv::Vec3d position_mm;
    cv::Matx33d covariance;
  };
  std::deque<TrackPoint> recent_;
  CommandRhythm rhythm_;
  LeadCheck lead_;
  bool pursuing_ = false;
  bool onset_ = false;  // the next pursue() is a pursuit's first
  double last_seen_s_ = 0;
};

}  // namespace vergence::control

// What every controller needs to know about the head: joint limits and their calibrated
// mapping, kinematics, each eye's camera model and the control settings. Rebuilt when runtime
// parameters or the calibration change.
#pragma once

#include <array>

#include "vergence/config/config.hpp"
#include "vergence/geometry/camera_model.hpp"
#include "vergence/geometry/head_calibration.hpp"
#include "vergence/geometry/head_kinematics.hpp"
#include "vergence/geometry/joint_calibration.hpp"
#include "vergence/rig/servo_controller.hpp"

namespace vergence::control {

struct ControlContext {
  ControlConfig control;
  ServosConfig servos;
  geometry::HeadKinematics head{100.0};
  std::array<geometry::CameraModel, 2> cameras;          // by Eye, each its own model
  std::array<geometry::JointCalibration, 4> joints{};    // by Joint

  // The configuration's nominal head (FoV or configured intrinsics per eye, identity joints)
  // for frames of `width` x `height` (0: the configured size), with a calibration on top.
  static ControlContext fromConfig(const Config& config, int width = 0, int height = 0,
                                   const geometry::HeadCalibration& calibration = {});

  const geometry::CameraModel& camera(geometry::Eye eye) const {
    return cameras[static_cast<int>(eye)];
  }
  const geometry::JointCalibration& calibration(Joint joint) const {
    return joints[static_cast<int>(joint)];
  }
  // Physical joint angle of a position, and the (unrounded) position of a physical angle.
  double angleOf(Joint joint, double position_qus) const;
  double positionOf(Joint joint, double physical_deg) const;
  // Rounded once and clamped to the limits; `at_limit` when the request lay outside them.
  int clampedPositionOf(Joint joint, double physical_deg, bool* at_limit = nullptr) const;
  geometry::AngleRange range(Joint joint) const;
  // Positions per physical degree of a joint.
  double qusPerDegree(Joint joint) const;
  // The physical angles of all four joints at these positions.
  geometry::HeadAngles anglesOf(const rig::JointPositions& positions) const;
  // One servo quantum of the vergence joints, in physical degrees (a command's resolution).
  double servoStepDeg() const;
};

}  // namespace vergence::control

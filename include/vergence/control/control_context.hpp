// What every controller needs to know about the head: joint limits, kinematics, camera model
// and the control settings. Rebuilt when runtime parameters change.
#pragma once

#include "vergence/config/config.hpp"
#include "vergence/geometry/camera_model.hpp"
#include "vergence/geometry/head_kinematics.hpp"

namespace vergence::control {

struct ControlContext {
  ControlConfig control;
  ServosConfig servos;
  geometry::HeadKinematics head{100.0};
  geometry::CameraModel camera;

  static ControlContext fromConfig(const Config& config);
  // One servo quantum of the vergence joints, in degrees (the angle resolution of a command).
  double servoStepDeg() const;
};

}  // namespace vergence::control

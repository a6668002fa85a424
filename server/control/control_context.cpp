// The head description the controllers share.
#include "vergence/control/control_context.hpp"

namespace vergence::control {

ControlContext ControlContext::fromConfig(const Config& config) {
  ControlContext context;
  context.control = config.control;
  context.servos = config.servos;
  context.head = geometry::HeadKinematics(config.rig.baseline_mm);
  context.camera =
      config.cameras.left_calibration
          ? geometry::CameraModel::fromCalibration(config.cameras.width, config.cameras.height,
                                                   *config.cameras.left_calibration)
          : geometry::CameraModel::fromFov(config.cameras.width, config.cameras.height,
                                           config.cameras.hfov_deg);
  return context;
}

double ControlContext::servoStepDeg() const {
  return 1.0 / servos.joint(Joint::Left).qus_per_degree;
}

}  // namespace vergence::control

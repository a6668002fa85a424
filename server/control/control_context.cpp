// The head description the controllers share, nominal or calibrated.
#include "vergence/control/control_context.hpp"

namespace vergence::control {

namespace {

geometry::CameraModel cameraModel(const Config& config, int width, int height,
                                  const std::optional<CameraCalibration>& fitted,
                                  const std::optional<CameraCalibration>& configured) {
  if (fitted) return geometry::CameraModel::fromCalibration(width, height, *fitted);
  if (configured) return geometry::CameraModel::fromCalibration(width, height, *configured);
  return geometry::CameraModel::fromFov(width, height, config.cameras.hfov_deg);
}

}  // namespace

ControlContext ControlContext::fromConfig(const Config& config, int width, int height,
                                          const geometry::HeadCalibration& calibration) {
  if (width <= 0) width = config.cameras.width;
  if (height <= 0) height = config.cameras.height;
  ControlContext context;
  context.control = config.control;
  context.servos = config.servos;
  context.head = geometry::HeadKinematics(
      config.rig.baseline_mm,
      calibration.optical_centre_ahead_mm.value_or(config.rig.optical_centre_ahead_mm));
  context.cameras = {cameraModel(config, width, height, calibration.cameras[0],
                                 config.cameras.left_calibration),
                     cameraModel(config, width, height, calibration.cameras[1],
                                 config.cameras.right_calibration)};
  context.joints = calibration.joints;
  return context;
}

double ControlContext::angleOf(Joint joint, double position_qus) const {
  return geometry::physicalAngle(servos.joint(joint), calibration(joint), position_qus);
}

double ControlContext::positionOf(Joint joint, double physical_deg) const {
  return geometry::positionForPhysical(servos.joint(joint), calibration(joint), physical_deg);
}

int ControlContext::clampedPositionOf(Joint joint, double physical_deg, bool* at_limit) const {
  return geometry::clampedPositionForPhysical(servos.joint(joint), calibration(joint),
                                              physical_deg, at_limit);
}

geometry::AngleRange ControlContext::range(Joint joint) const {
  return geometry::physicalRange(servos.joint(joint), calibration(joint));
}

double ControlContext::qusPerDegree(Joint joint) const {
  return geometry::physicalQusPerDegree(servos.joint(joint), calibration(joint));
}

geometry::HeadAngles ControlContext::anglesOf(const rig::JointPositions& p) const {
  const auto angle = [&](Joint j) { return angleOf(j, p[static_cast<int>(j)]); };
  return {angle(Joint::Pan), angle(Joint::Tilt), angle(Joint::Left), angle(Joint::Right)};
}

double ControlContext::servoStepDeg() const {
  return 0.5 * (1.0 / qusPerDegree(Joint::Left) + 1.0 / qusPerDegree(Joint::Right));
}

}  // namespace vergence::control

// Pixel and servo quantisation through geometry/uncertainty.hpp.
#include "vergence/experiment/quantisation_floor.hpp"

#include <cmath>

#include "vergence/geometry/camera_model.hpp"
#include "vergence/geometry/uncertainty.hpp"

namespace vergence::experiment {

namespace {

double focalPx(const CamerasConfig& c) {
  const auto fx = [&](const std::optional<CameraCalibration>& calibration) {
    return calibration
               ? geometry::CameraModel::fromCalibration(c.width, c.height, *calibration).fx()
               : geometry::CameraModel::fromFov(c.width, c.height, c.hfov_deg).fx();
  };
  return 0.5 * (fx(c.left_calibration) + fx(c.right_calibration));
}

}  // namespace

QuantisationFloor quantisationFloor(const Config& config, double distance_mm) {
  // A uniform quantum q has sigma q / sqrt(12); depthUncertaintyMm applies that to the servo
  // step itself and takes the pixel sigma as given.
  const double pixel_sigma = 1.0 / std::sqrt(12.0);
  const double left_step = 1.0 / config.servos.joint(Joint::Left).qus_per_degree;
  const double right_step = 1.0 / config.servos.joint(Joint::Right).qus_per_degree;
  // The function takes one step for both eyes; the root mean square of the two is exact for it.
  const double servo_step = std::sqrt(0.5 * (left_step * left_step + right_step * right_step));
  geometry::DepthUncertaintyInputs in{distance_mm, config.rig.baseline_mm, focalPx(config.cameras),
                                      pixel_sigma, 0.0};
  QuantisationFloor floor;
  floor.pixel_mm = geometry::depthUncertaintyMm(in);
  in.pixel_sigma_px = 0;
  in.servo_step_deg = servo_step;
  floor.servo_mm = geometry::depthUncertaintyMm(in);
  in.pixel_sigma_px = pixel_sigma;
  floor.total_mm = geometry::depthUncertaintyMm(in);
  return floor;
}

}  // namespace vergence::experiment

// What calibration learns about one head, as the controllers use it: each joint's offset and
// scale, each eye's camera model, where the optical centres sit on their axes, each camera's
// latency. Empty (all nominal) until something has been fitted.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "vergence/config/config.hpp"
#include "vergence/geometry/joint_calibration.hpp"

namespace vergence::geometry {

struct HeadCalibration {
  std::array<JointCalibration, 4> joints{};                 // by Joint
  std::array<std::optional<CameraCalibration>, 2> cameras;  // by Eye; none: the configuration's
  std::optional<double> optical_centre_ahead_mm;            // none: the configuration's
  std::array<std::optional<double>, 2> latency_s;           // by Eye; none: the configuration's
  // Covariance of (left offset, left scale, right offset, right scale), deg and 1: how well the
  // vergence is known, for the depth's error bar. None: not fitted.
  std::optional<std::array<double, 16>> vergence_covariance;
};

}  // namespace vergence::geometry

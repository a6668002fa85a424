// Calibration results as JSON, for the API and the calibration file: samples, the fitted
// head, the fit's parameters with their uncertainties.
#pragma once

#include <nlohmann/json.hpp>

#include "vergence/calibration/calibration_sample.hpp"
#include "vergence/calibration/known_distance_fit.hpp"
#include "vergence/geometry/head_calibration.hpp"

namespace vergence::calibration {

nlohmann::json toJson(const CalibrationSample& sample);
// Throws std::runtime_error naming the key when `j` is not a sample.
CalibrationSample sampleFromJson(const nlohmann::json& j);

nlohmann::json toJson(const geometry::HeadCalibration& calibration);
geometry::HeadCalibration headCalibrationFromJson(const nlohmann::json& j);

nlohmann::json toJson(const KnownDistanceFit& fit);

}  // namespace vergence::calibration

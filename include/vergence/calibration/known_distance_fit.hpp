// Procedure 1, the seed's method done by least squares: from samples of the face at known
// places, each eye's boresight (its neutral offset together with the angle of its principal
// point, which samples straight ahead cannot tell apart) and scale, the tilt offset, the
// vertical misalignment of the eyes, and (from off-axis samples and pan steps) the pan offset
// and scale. Levenberg-Marquardt on the pixel residuals, with broad priors on the nominal
// values so that what the samples cannot tell stays nominal and says so in its uncertainty.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "vergence/calibration/calibration_sample.hpp"
#include "vergence/control/control_context.hpp"
#include "vergence/geometry/head_calibration.hpp"

namespace vergence::calibration {

// The samples cannot determine a fit (fewer than two distinct distances, ...).
class TooFewSamples : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct FittedParameter {
  std::string name;   // e.g. "left.offset_deg"
  double value = 0;
  double sigma = 0;   // one sigma, from the fit's covariance scaled by its residual spread
  double nominal = 0;
  bool fitted = false;  // false: held at the nominal value (the samples cannot tell it)
};

struct KnownDistanceFit {
  geometry::HeadCalibration calibration;  // the joints, and the eyes' cameras (vertical skew)
  std::vector<FittedParameter> parameters;
  std::vector<double> residual_mm;   // per sample: depth through the fit minus the known depth
  std::vector<cv::Vec4d> residual_px;  // per sample: left x, left y, right x, right y
  std::optional<std::size_t> dropped;  // the sample left out as an outlier (from five)
  double rms_px = 0;
  int distances = 0;                   // distinct distances among the samples used
};

struct KnownDistanceOptions {
  bool fit_optical_centre = false;  // also fit where the optical centres sit (needs 3 distances)
  double min_span_deg = 5.0;        // a neck joint's scale is fitted when its samples span this
};

// Fits on top of `nominal` (the configuration's head: its cameras, joint limits, kinematics;
// any joint calibration in it is ignored). Throws TooFewSamples.
KnownDistanceFit fitKnownDistances(const control::ControlContext& nominal,
                                   const std::vector<CalibrationSample>& samples,
                                   const KnownDistanceOptions& options = {});

// The number of distinct distances (to the millimetre) among the samples.
int distinctDistances(const std::vector<CalibrationSample>& samples);

}  // namespace vergence::calibration

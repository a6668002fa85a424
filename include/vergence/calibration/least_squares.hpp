// A small Levenberg-Marquardt solver for the calibration fits: a dozen parameters, a few
// hundred residuals, numeric Jacobian. Returns the covariance (J^T J)^-1 at the solution.
#pragma once

#include <functional>
#include <vector>

#include <opencv2/core.hpp>

namespace vergence::calibration {

// Fills `residuals` (weighted, so that each is in units of its own sigma) for parameters `x`.
using ResidualFunction = std::function<void(const std::vector<double>& x, std::vector<double>& residuals)>;

struct LeastSquaresResult {
  std::vector<double> x;
  cv::Mat covariance;  // CV_64F, parameters x parameters: (J^T J)^-1, unscaled
  double cost = 0;     // sum of squared residuals
  int residuals = 0;
  int iterations = 0;
  bool converged = false;
};

// `steps`: the finite-difference step per parameter (about a thousandth of its expected range).
LeastSquaresResult solveLeastSquares(const ResidualFunction& f, std::vector<double> x0,
                                     const std::vector<double>& steps, int max_iterations = 100);

}  // namespace vergence::calibration

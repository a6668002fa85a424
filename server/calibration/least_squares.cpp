// Levenberg-Marquardt with a central-difference Jacobian and Marquardt's diagonal scaling.
#include "vergence/calibration/least_squares.hpp"

#include <cmath>
#include <numeric>

namespace vergence::calibration {

namespace {

double sumOfSquares(const std::vector<double>& r) {
  return std::inner_product(r.begin(), r.end(), r.begin(), 0.0);
}

cv::Mat jacobian(const ResidualFunction& f, const std::vector<double>& x,
                 const std::vector<double>& steps, std::size_t rows) {
  cv::Mat j(static_cast<int>(rows), static_cast<int>(x.size()), CV_64F);
  std::vector<double> plus, minus, probe = x;
  for (std::size_t k = 0; k < x.size(); ++k) {
    probe[k] = x[k] + steps[k];
    f(probe, plus);
    probe[k] = x[k] - steps[k];
    f(probe, minus);
    probe[k] = x[k];
    for (std::size_t i = 0; i < rows; ++i) {
      j.at<double>(static_cast<int>(i), static_cast<int>(k)) = (plus[i] - minus[i]) / (2 * steps[k]);
    }
  }
  return j;
}

}  // namespace

LeastSquaresResult solveLeastSquares(const ResidualFunction& f, std::vector<double> x,
                                     const std::vector<double>& steps, int max_iterations) {
  LeastSquaresResult result;
  std::vector<double> r;
  f(x, r);
  double cost = sumOfSquares(r);
  double lambda = 1e-3;
  const int n = static_cast<int>(x.size());
  cv::Mat jtj;
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    result.iterations = iteration + 1;
    const cv::Mat j = jacobian(f, x, steps, r.size());
    jtj = j.t() * j;
    const cv::Mat g = j.t() * cv::Mat(r, false);
    bool improved = false;
    for (int attempt = 0; attempt < 12 && !improved; ++attempt) {
      cv::Mat damped = jtj.clone();
      for (int k = 0; k < n; ++k) damped.at<double>(k, k) *= 1.0 + lambda;
      cv::Mat dx;
      if (!cv::solve(damped, -g, dx, cv::DECOMP_CHOLESKY) && !cv::solve(damped, -g, dx, cv::DECOMP_SVD)) {
        lambda *= 10;
        continue;
      }
      std::vector<double> trial = x;
      for (int k = 0; k < n; ++k) trial[k] += dx.at<double>(k);
      std::vector<double> trial_r;
      f(trial, trial_r);
      const double trial_cost = sumOfSquares(trial_r);
      if (std::isfinite(trial_cost) && trial_cost <= cost) {
        const double gain = cost - trial_cost;
        x = trial;
        r = trial_r;
        cost = trial_cost;
        lambda = std::max(lambda / 3, 1e-9);
        improved = true;
        // Converged when a step no longer changes the cost (relatively) or the parameters.
        double step_norm = 0;
        for (int k = 0; k < n; ++k) step_norm = std::max(step_norm, std::abs(dx.at<double>(k)) / steps[k]);
        if (gain <= 1e-12 * (1 + cost) || step_norm < 1e-4) result.converged = true;
      } else {
        lambda *= 4;
      }
    }
    if (!improved) {
      result.converged = true;  // no step improves on this point: a minimum (to precision)
      break;
    }
    if (result.converged) break;
  }
  const cv::Mat j = jacobian(f, x, steps, r.size());
  jtj = j.t() * j;
  cv::invert(jtj, result.covariance, cv::DECOMP_SVD);
  result.x = x;
  result.cost = cost;
  result.residuals = static_cast<int>(r.size());
  return result;
}

}  // namespace vergence::calibration

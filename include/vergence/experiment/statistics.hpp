// The seed's statistics, pure: each distance's sample mean and standard deviation (n - 1, as
// its tables print them), its accuracy metric (equation 5.1) and the mean relative error.
#pragma once

#include <cstddef>
#include <vector>

namespace vergence::experiment {

struct SampleStats {
  std::size_t n = 0;
  double mean = 0;
  double std = 0;  // sample standard deviation (n - 1); 0 below two values
};

SampleStats sampleStats(const std::vector<double>& values);

// The readings at one true distance (any unit, the same for both).
struct DistanceReadings {
  double true_value = 0;
  std::vector<double> readings;
};

// Equation 5.1: sum over the distances of |mean_i - actual_i|, divided by their number N.
// A distance without any reading counts as wholly wrong (its true value), so failures show.
double equation51(const std::vector<DistanceReadings>& distances);
// Mean over every reading of |reading - true| / true; 0 without readings.
double meanRelativeError(const std::vector<DistanceReadings>& distances);

}  // namespace vergence::experiment

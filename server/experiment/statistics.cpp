// Mean, sample standard deviation, equation 5.1 and the mean relative error.
#include "vergence/experiment/statistics.hpp"

#include <cmath>
#include <numeric>

namespace vergence::experiment {

SampleStats sampleStats(const std::vector<double>& values) {
  SampleStats s;
  s.n = values.size();
  if (s.n == 0) return s;
  s.mean = std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(s.n);
  if (s.n < 2) return s;
  double squares = 0;
  for (double v : values) squares += (v - s.mean) * (v - s.mean);
  s.std = std::sqrt(squares / static_cast<double>(s.n - 1));
  return s;
}

double equation51(const std::vector<DistanceReadings>& distances) {
  if (distances.empty()) return 0;
  double sum = 0;
  for (const DistanceReadings& d : distances) {
    sum += d.readings.empty() ? std::abs(d.true_value)
                              : std::abs(sampleStats(d.readings).mean - d.true_value);
  }
  return sum / static_cast<double>(distances.size());
}

double meanRelativeError(const std::vector<DistanceReadings>& distances) {
  double sum = 0;
  std::size_t count = 0;
  for (const DistanceReadings& d : distances) {
    for (double r : d.readings) {
      sum += std::abs(r - d.true_value) / d.true_value;
      ++count;
    }
  }
  return count ? sum / static_cast<double>(count) : 0;
}

}  // namespace vergence::experiment

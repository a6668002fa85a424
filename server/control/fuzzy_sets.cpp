// Membership functions, sum aggregation and centroid defuzzification.
#include "vergence/control/fuzzy_sets.hpp"

#include <algorithm>
#include <cmath>

namespace vergence::control::fuzzy {

double GaussianSet::degree(double x) const {
  if ((open == Open::Below && x <= centre) || (open == Open::Above && x >= centre)) return 1.0;
  const double z = (x - centre) / sigma;
  return std::exp(-0.5 * z * z);
}

double TrapezoidSet::degree(double x) const {
  if (x < a || x > d) return 0.0;
  if (x < b) return b > a ? (x - a) / (b - a) : 1.0;
  if (x <= c) return 1.0;
  return d > c ? (d - x) / (d - c) : 1.0;
}

double aggregateSum(const std::vector<FiredSet>& fired, double x) {
  double sum = 0;
  for (const FiredSet& f : fired) sum += std::min(f.truth, f.set.degree(x));
  return sum;
}

double centroid(const std::vector<FiredSet>& fired, double lo, double hi, int samples,
                double* area) {
  const double step = (hi - lo) / samples;
  double mass = 0, moment = 0;
  for (int i = 0; i < samples; ++i) {
    const double x = lo + (i + 0.5) * step;
    const double y = aggregateSum(fired, x);
    mass += y * step;
    moment += x * y * step;
  }
  if (area) *area = mass;
  return mass > 0 ? moment / mass : 0.0;
}

}  // namespace vergence::control::fuzzy

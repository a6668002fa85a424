// Degrees per second (squared) to the Maestro's speed and acceleration units and back.
#include "vergence/maestro/units.hpp"

#include <algorithm>
#include <cmath>

namespace vergence::maestro {
namespace {
// One speed unit is 0.25 us (1 qus) per 10 ms = 100 qus/s.
constexpr double kQusPerSecondPerSpeedUnit = 100.0;
// One acceleration unit is 1 qus per 10 ms per 80 ms = 1 / (0.01 * 0.08) = 1250 qus/s^2.
constexpr double kQusPerSecond2PerAccelUnit = 1250.0;
}  // namespace

int speedUnits(double speed_deg_s, double qus_per_degree) {
  if (!(speed_deg_s > 0)) return 0;
  const double units = std::round(speed_deg_s * qus_per_degree / kQusPerSecondPerSpeedUnit);
  return static_cast<int>(std::clamp(units, 1.0, 16383.0));
}

int accelerationUnits(double accel_deg_s2, double qus_per_degree) {
  if (!(accel_deg_s2 > 0)) return 0;
  const double units = std::round(accel_deg_s2 * qus_per_degree / kQusPerSecond2PerAccelUnit);
  return static_cast<int>(std::clamp(units, 1.0, 255.0));
}

double speedQusPerSecond(int speed_units) {
  return speed_units * kQusPerSecondPerSpeedUnit;
}
double accelerationQusPerSecond2(int accel_units) {
  return accel_units * kQusPerSecond2PerAccelUnit;
}

}  // namespace vergence::maestro

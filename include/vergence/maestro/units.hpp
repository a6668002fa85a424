// Per-joint speed and acceleration limits from the configuration's degrees into the Maestro's
// units: speed in 0.25 us per 10 ms, acceleration in 0.25 us per 10 ms per 80 ms.
#pragma once

#include "vergence/config/config.hpp"

namespace vergence::maestro {

// 0 (unlimited) stays 0; any positive limit is at least 1, speed at most 16383.
int speedUnits(double speed_deg_s, double qus_per_degree);
// 0 (unlimited) stays 0; a positive limit is clamped to 1..255.
int accelerationUnits(double accel_deg_s2, double qus_per_degree);
// Back to physical rates, for the simulator and the settle model: qus/s and qus/s^2.
double speedQusPerSecond(int speed_units);
double accelerationQusPerSecond2(int accel_units);

}  // namespace vergence::maestro

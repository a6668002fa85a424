// The depth error no controller can beat at a distance: a reading straight ahead is made of
// two eye angles, each known only to one servo step (1 qus / qus_per_degree) and, from the
// image, to one pixel (through the camera model's fx). Uniform quanta, one sigma.
#pragma once

#include "vergence/config/config.hpp"

namespace vergence::experiment {

struct QuantisationFloor {
  double pixel_mm = 0;  // one-pixel quantum alone
  double servo_mm = 0;  // one-servo-step quantum alone
  double total_mm = 0;  // both, in quadrature
};

QuantisationFloor quantisationFloor(const Config& config, double distance_mm);

}  // namespace vergence::experiment

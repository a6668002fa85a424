// One line of terminal progress for a running experiment: a bar, the share done, what is in
// progress and the time left, e.g.
// "[#########...........]  45%  geometric, 100 mm, ideal (run 1/4)  sample 3/5  40 cm  measuring
// ETA 0:12"
#pragma once

#include <optional>
#include <string>

#include "vergence/experiment/depth_experiment.hpp"

namespace vergence::experiment {

std::string progressLine(const DepthProgress& progress, int samples, const std::string& run,
                         int bar_width = 20);
// "1:05", "1:02:03"; "--:--" without an estimate.
std::string clockText(std::optional<double> seconds);

}  // namespace vergence::experiment

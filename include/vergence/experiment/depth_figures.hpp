// The seed's figures for our runs: figure 4.2's kind (mean +- std against the true distance,
// with y = x and the seed's own points) and figure 5.1 (equation 5.1 per experiment, ours
// beside the seed's), as SVG documents.
#pragma once

#include <string>
#include <vector>

#include "vergence/experiment/depth_summary.hpp"

namespace vergence::experiment {

std::string meanErrorFigureSvg(const DepthSummary& summary);
// Groups by mode and baseline: the seed's bar where it has one, then one bar per run label.
std::string accuracyFigureSvg(const std::vector<DepthSummary>& runs);

}  // namespace vergence::experiment

// A depth run written out: the table as the seed printed it with the seed's figures and the
// quantisation floor beside ours, the trials and the summary as CSV, everything as JSON.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "vergence/experiment/depth_summary.hpp"

namespace vergence::experiment {

std::string depthTable(const DepthSummary& summary);
// Several runs' headline figures side by side (uncalibrated beside calibrated, modes, ...).
std::string comparisonTable(const std::vector<DepthSummary>& runs);

// One row per test fixation (centimetres, as the seed's tables).
std::string trialsCsv(const DepthExperimentResult& result);
// One row per distance: mean, std, the seed's, the floor.
std::string summaryCsv(const DepthSummary& summary);

nlohmann::json summaryJson(const DepthSummary& summary);
nlohmann::json trialJson(const DepthTrial& trial);
nlohmann::json resultJson(const DepthExperimentResult& result, const DepthSummary& summary);

}  // namespace vergence::experiment

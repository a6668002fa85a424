// The files a depth run leaves in its output folder: result.json, trials.csv, summary.csv,
// table.txt and figure_4_2.svg per run; summary.json, tables.txt and figure_5_1.svg over all.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "vergence/experiment/depth_summary.hpp"

namespace vergence::experiment {

struct RunOutput {
  std::string name;  // folder name: geometric-100mm-ideal
  DepthExperimentResult result;
  DepthSummary summary;
};

std::string runFolderName(const DepthSummary& summary);
// Throws std::runtime_error naming the file that could not be written.
void writeRunFiles(const std::filesystem::path& folder, const RunOutput& run);
void writeOverviewFiles(const std::filesystem::path& folder, const std::vector<RunOutput>& runs);
void writeTextFile(const std::filesystem::path& path, const std::string& text);

}  // namespace vergence::experiment

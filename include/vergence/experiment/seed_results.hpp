// The seed report's depth results as data: its tables 4.1-4.4 (five samples at each of 18
// distances, with the mean and standard deviation it printed) and its figure 5.1 (equation
// 5.1 per experiment), so that every run can be shown beside the figure it must beat.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace vergence::experiment {

struct SeedRow {
  double distance_cm;
  std::array<double, 5> samples_cm;
  double printed_mean_cm;  // as printed, one decimal
  double printed_std_cm;   // as printed, one decimal (the sample standard deviation, n - 1)
};

struct SeedTable {
  std::string table;  // "4.1"
  std::string mode;   // gradual | geometric
  double baseline_mm;
  std::array<SeedRow, 18> rows;
  double figure_5_1_cm;  // the seed's equation 5.1 as its figure 5.1 gives it (two decimals)
};

const std::vector<SeedTable>& seedTables();
// The seed's experiment for a mode and baseline, when it ran one.
std::optional<SeedTable> seedTableFor(const std::string& mode, double baseline_mm);

}  // namespace vergence::experiment

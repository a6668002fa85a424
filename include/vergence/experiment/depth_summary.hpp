// A depth run reduced to the seed's figures: per distance the readings, their mean and
// standard deviation, the quantisation floor and the seed's own row; over the run equation 5.1,
// the mean relative error and the commands and time per fixation, each beside the seed's.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "vergence/config/config.hpp"
#include "vergence/experiment/depth_experiment.hpp"
#include "vergence/experiment/quantisation_floor.hpp"
#include "vergence/experiment/seed_results.hpp"
#include "vergence/experiment/statistics.hpp"

namespace vergence::experiment {

struct DistanceSummary {
  double true_mm = 0;
  std::vector<std::optional<double>> readings_mm;  // per sample run so far; nullopt: no reading
  SampleStats stats_mm;                            // over the readings there are
  int failures = 0;
  QuantisationFloor floor;
  std::optional<SeedRow> seed;  // the seed's row at this distance
  double mean_time_s = 0;
  double mean_commands = 0;  // all four joints, per test fixation
};

struct DepthSummary {
  std::string mode;
  double baseline_mm = 0;
  std::string label;  // what else sets this run apart: the profile, calibrated or not
  std::string rule;   // when the reading is taken
  int samples = 0;
  std::vector<DistanceSummary> distances;
  double equation_5_1_cm = 0;
  double mean_relative_error = 0;
  int readings = 0;
  int failures = 0;
  double commands_per_fixation = 0;
  double mean_time_s = 0;
  double max_time_s = 0;
  std::optional<SeedTable> seed;               // the seed's experiment for this mode and baseline
  std::optional<double> seed_equation_5_1_cm;  // on the same distances, from its samples
  std::optional<double> seed_mean_relative_error;  // likewise
  bool seed_list = false;  // the run used the seed's 18 distances (its figure 5.1 compares as is)
};

// Works on a partial result too (the trials so far).
DepthSummary summarise(const DepthExperimentResult& result, const Config& config,
                       const std::string& label);

}  // namespace vergence::experiment

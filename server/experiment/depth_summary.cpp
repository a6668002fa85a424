// Reducing a depth run's trials to per-distance statistics and run figures, beside the seed's.
#include "vergence/experiment/depth_summary.hpp"

#include <algorithm>
#include <cmath>

namespace vergence::experiment {

namespace {

std::optional<SeedRow> seedRowAt(const std::optional<SeedTable>& table, double distance_mm) {
  if (!table) return std::nullopt;
  for (const SeedRow& row : table->rows) {
    if (std::abs(row.distance_cm * 10.0 - distance_mm) < 0.5) return row;
  }
  return std::nullopt;
}

std::uint64_t commandsOf(const FixationResult& r) {
  std::uint64_t total = 0;
  for (auto m : r.moves) total += m;
  return total;
}

bool sameList(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::abs(a[i] - b[i]) > 0.5) return false;
  }
  return true;
}

}  // namespace

DepthSummary summarise(const DepthExperimentResult& result, const Config& config,
                       const std::string& label) {
  const DepthExperimentOptions& options = result.options;
  DepthSummary s;
  s.mode = options.mode;
  s.baseline_mm = config.rig.baseline_mm;
  s.label = label;
  s.rule = readingRuleName(readingRuleFor(options.mode));
  s.samples = options.samples;
  s.seed = seedTableFor(options.mode, config.rig.baseline_mm);
  s.seed_list = sameList(options.distances_mm, seedDistancesMm());
  s.distances.resize(options.distances_mm.size());
  for (std::size_t i = 0; i < options.distances_mm.size(); ++i) {
    DistanceSummary& d = s.distances[i];
    d.true_mm = options.distances_mm[i];
    d.floor = quantisationFloor(config, d.true_mm);
    d.seed = seedRowAt(s.seed, d.true_mm);
  }
  double time_sum = 0, commands_sum = 0;
  std::vector<int> per_distance(s.distances.size(), 0);
  for (const DepthTrial& t : result.trials) {
    if (t.index >= s.distances.size()) continue;
    DistanceSummary& d = s.distances[t.index];
    const bool read = t.result.converged && t.result.depth_mm;
    d.readings_mm.push_back(read ? t.result.depth_mm : std::nullopt);
    if (!read) {
      ++d.failures;
      ++s.failures;
    } else {
      ++s.readings;
    }
    d.mean_time_s += t.result.time_s;
    d.mean_commands += static_cast<double>(commandsOf(t.result));
    ++per_distance[t.index];
    time_sum += t.result.time_s;
    commands_sum += static_cast<double>(commandsOf(t.result));
    s.max_time_s = std::max(s.max_time_s, t.result.time_s);
  }
  std::vector<DistanceReadings> ours, seeds;
  bool seed_everywhere = s.seed.has_value();
  for (std::size_t i = 0; i < s.distances.size(); ++i) {
    DistanceSummary& d = s.distances[i];
    if (per_distance[i] > 0) {
      d.mean_time_s /= per_distance[i];
      d.mean_commands /= per_distance[i];
    }
    DistanceReadings readings{d.true_mm, {}};
    for (const auto& r : d.readings_mm) {
      if (r) readings.readings.push_back(*r);
    }
    d.stats_mm = sampleStats(readings.readings);
    // Only distances the run has reached count; a distance still to come is not a failure.
    if (!d.readings_mm.empty()) ours.push_back(readings);
    if (d.seed && !d.readings_mm.empty()) {
      DistanceReadings seed{d.seed->distance_cm,
                            {d.seed->samples_cm.begin(), d.seed->samples_cm.end()}};
      seeds.push_back(seed);
    } else if (!d.readings_mm.empty()) {
      seed_everywhere = false;
    }
  }
  s.equation_5_1_cm = equation51(ours) / 10.0;
  s.mean_relative_error = meanRelativeError(ours);
  const std::size_t trials = result.trials.size();
  if (trials > 0) {
    s.mean_time_s = time_sum / static_cast<double>(trials);
    s.commands_per_fixation = commands_sum / static_cast<double>(trials);
  }
  if (seed_everywhere && !seeds.empty()) {
    s.seed_equation_5_1_cm = equation51(seeds);
    s.seed_mean_relative_error = meanRelativeError(seeds);
  }
  return s;
}

}  // namespace vergence::experiment

// Figures 4.2 and 5.1 of the seed, drawn for our runs.
#include "vergence/experiment/depth_figures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "vergence/experiment/svg_plot.hpp"

namespace vergence::experiment {

namespace {

constexpr const char* kOurs = "#1f6fd1";
constexpr const char* kSeed = "#9a9a9a";
constexpr const char* kIdeal = "#444444";
const std::vector<std::string> kRunColours{"#1f6fd1", "#e07b00", "#2a9d3a", "#b0309a", "#c0392b"};

std::string experimentName(const std::string& mode, double baseline_mm) {
  char text[96];
  std::snprintf(text, sizeof text, "%s, %.0f mm", mode.c_str(), baseline_mm);
  return text;
}

}  // namespace

std::string meanErrorFigureSvg(const DepthSummary& s) {
  XyPlot plot;
  plot.title = experimentName(s.mode, s.baseline_mm) + (s.label.empty() ? "" : ", " + s.label) +
               ": mean and standard deviation against the true distance";
  double top = 10;
  PlotSeries ours{"vergence (mean +- std)", kOurs, {}, false, false, true};
  PlotSeries seed{"the seed (its table " + (s.seed ? s.seed->table : std::string("-")) + ")",
                  kSeed,
                  {},
                  false,
                  false,
                  true};
  for (const DistanceSummary& d : s.distances) {
    const double x = d.true_mm / 10.0;
    top = std::max(top, x);
    if (d.stats_mm.n > 0) {
      ours.points.push_back({x, d.stats_mm.mean / 10.0, d.stats_mm.std / 10.0});
      top = std::max(top, (d.stats_mm.mean + d.stats_mm.std) / 10.0);
    }
    // The seed's points a little to the right so both error bars show.
    if (d.seed) {
      seed.points.push_back({x + 0.8, d.seed->printed_mean_cm, d.seed->printed_std_cm});
      top = std::max(top, d.seed->printed_mean_cm + d.seed->printed_std_cm);
    }
  }
  top = std::ceil(top / 20.0) * 20.0;
  plot.x = {"true distance (cm)", 0, top, top > 100 ? 20.0 : 10.0};
  plot.y = {"measured depth (cm)", 0, top, top > 100 ? 20.0 : 10.0};
  plot.series.push_back({"y = x", kIdeal, {{0, 0, 0}, {top, top, 0}}, true, true, false});
  if (!seed.points.empty()) plot.series.push_back(seed);
  plot.series.push_back(ours);
  return xyPlotSvg(plot);
}

std::string accuracyFigureSvg(const std::vector<DepthSummary>& runs) {
  BarChart chart;
  chart.title = "Equation 5.1 per experiment (lower is better): the seed's figure 5.1 beside ours";
  chart.y_label = "equation 5.1 (cm)";
  std::vector<std::string> labels;
  for (const DepthSummary& s : runs) {
    const std::string label = s.label.empty() ? "vergence" : "vergence, " + s.label;
    if (std::find(labels.begin(), labels.end(), label) == labels.end()) labels.push_back(label);
  }
  chart.bar_names.push_back("the seed (figure 5.1; on a shorter list its own samples there)");
  chart.bar_colours.push_back(kSeed);
  for (std::size_t i = 0; i < labels.size(); ++i) {
    chart.bar_names.push_back(labels[i]);
    chart.bar_colours.push_back(kRunColours[i % kRunColours.size()]);
  }
  // The seed's four experiments first, in its order, then any other mode or baseline run.
  std::vector<std::pair<std::string, double>> experiments;
  for (const SeedTable& t : seedTables()) experiments.emplace_back(t.mode, t.baseline_mm);
  for (const DepthSummary& s : runs) {
    const auto key = std::make_pair(s.mode, s.baseline_mm);
    if (std::find(experiments.begin(), experiments.end(), key) == experiments.end())
      experiments.push_back(key);
  }
  for (const auto& [mode, baseline] : experiments) {
    BarGroup group{experimentName(mode, baseline), std::vector<double>(chart.bar_names.size(), -1)};
    bool any = false;
    for (const DepthSummary& s : runs) {
      if (s.mode != mode || std::abs(s.baseline_mm - baseline) > 0.5) continue;
      const std::string label = s.label.empty() ? "vergence" : "vergence, " + s.label;
      const auto at = std::find(labels.begin(), labels.end(), label) - labels.begin();
      group.values[static_cast<std::size_t>(at) + 1] = s.equation_5_1_cm;
      // The seed's figure for the full list, its own samples on the same distances otherwise.
      if (s.seed && s.seed_list)
        group.values[0] = s.seed->figure_5_1_cm;
      else if (s.seed_equation_5_1_cm)
        group.values[0] = *s.seed_equation_5_1_cm;
      any = true;
    }
    if (!any) {
      if (auto seed = seedTableFor(mode, baseline)) group.values[0] = seed->figure_5_1_cm;
    }
    chart.groups.push_back(group);
  }
  return barChartSvg(chart);
}

}  // namespace vergence::experiment

// Tables, CSV and JSON of a depth run.
#include "vergence/experiment/depth_report.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace vergence::experiment {

namespace {

using nlohmann::json;

std::string format(const char* fmt, double value) {
  char text[64];
  std::snprintf(text, sizeof text, fmt, value);
  return text;
}

std::string cm(double mm, const char* fmt = "%.3f") {
  return format(fmt, mm / 10.0);
}

json optionalJson(const std::optional<double>& v) {
  return v ? json(*v) : json(nullptr);
}

json fixationJson(const FixationResult& r) {
  return {
      {"converged", r.converged},
      {"on_target", r.on_target},
      {"depth_mm", optionalJson(r.depth_mm)},
      {"sigma_mm", optionalJson(r.sigma_mm)},
      {"seed_depth_mm", optionalJson(r.seed_depth_mm)},
      {"frames", r.frames},
      {"time_s", r.time_s},
      {"moves",
       {{"pan", r.moves[0]}, {"tilt", r.moves[1]}, {"left", r.moves[2]}, {"right", r.moves[3]}}},
      {"fixations", r.fixations},
      {"failure", r.failure.empty() ? json(nullptr) : json(r.failure)}};
}

std::string heading(const DepthSummary& s) {
  std::ostringstream out;
  out << s.mode << ", " << format("%.0f", s.baseline_mm) << " mm baseline";
  if (!s.label.empty()) out << ", " << s.label;
  out << ": " << s.distances.size() << " distances x " << s.samples << " samples, read " << s.rule;
  if (s.seed) out << " (the seed's table " << s.seed->table << " beside)";
  return out.str();
}

std::string seedFigure(const DepthSummary& s) {
  if (s.seed && s.seed_list) return format("%.2f cm (its figure 5.1)", s.seed->figure_5_1_cm);
  if (s.seed_equation_5_1_cm) return format("%.2f cm on these distances", *s.seed_equation_5_1_cm);
  return "none at this mode and baseline";
}

}  // namespace

std::string depthTable(const DepthSummary& s) {
  std::ostringstream out;
  out << heading(s) << "\n";
  out << "    cm |";
  for (int i = 0; i < s.samples; ++i) out << format("  sample %.0f |", i + 1.0);
  out << "    mean |   std |  seed mean | seed std | floor cm | cmds | time s\n";
  for (const DistanceSummary& d : s.distances) {
    out << format("%6.0f |", d.true_mm / 10.0);
    for (int i = 0; i < s.samples; ++i) {
      if (i < static_cast<int>(d.readings_mm.size())) {
        out << (d.readings_mm[i] ? format(" %9.3f |", *d.readings_mm[i] / 10.0) : "    failed |");
      } else {
        out << "         - |";
      }
    }
    if (d.stats_mm.n > 0) {
      out << format(" %7.2f |", d.stats_mm.mean / 10.0)
          << format(" %5.2f |", d.stats_mm.std / 10.0);
    } else {
      out << "       - |     - |";
    }
    if (d.seed) {
      out << format(" %10.1f |", d.seed->printed_mean_cm)
          << format(" %8.1f |", d.seed->printed_std_cm);
    } else {
      out << "          - |        - |";
    }
    out << format(" %8.3f |", d.floor.total_mm / 10.0) << format(" %4.1f |", d.mean_commands)
        << format(" %6.2f\n", d.mean_time_s);
  }
  out << "equation 5.1: ours " << format("%.3f cm", s.equation_5_1_cm) << ", seed " << seedFigure(s)
      << "; mean relative error: ours " << format("%.2f %%", 100 * s.mean_relative_error);
  if (s.seed_mean_relative_error)
    out << ", seed " << format("%.2f %%", 100 * *s.seed_mean_relative_error);
  out << "\nfailed " << s.failures << " of " << (s.readings + s.failures)
      << "; commands per fixation " << format("%.1f", s.commands_per_fixation)
      << "; time per fixation mean " << format("%.2f s", s.mean_time_s) << ", max "
      << format("%.2f s", s.max_time_s) << "\n";
  return out.str();
}

std::string comparisonTable(const std::vector<DepthSummary>& runs) {
  std::ostringstream out;
  out << "| experiment | eq. 5.1, seed | eq. 5.1, ours | mean rel. error, seed | mean rel. error, "
         "ours | failed | commands per fixation |\n"
      << "|---|---|---|---|---|---|---|\n";
  for (const DepthSummary& s : runs) {
    out << "| " << s.mode << ", " << format("%.0f", s.baseline_mm) << " mm";
    if (!s.label.empty()) out << ", " << s.label;
    out << " | ";
    if (s.seed && s.seed_list) {
      out << format("%.2f cm", s.seed->figure_5_1_cm);
    } else if (s.seed_equation_5_1_cm) {
      out << format("%.2f cm", *s.seed_equation_5_1_cm);
    } else {
      out << "-";
    }
    out << " | " << format("%.3f cm", s.equation_5_1_cm) << " | "
        << (s.seed_mean_relative_error ? format("%.2f %%", 100 * *s.seed_mean_relative_error) : "-")
        << " | " << format("%.2f %%", 100 * s.mean_relative_error) << " | " << s.failures << " of "
        << (s.readings + s.failures) << " | " << format("%.1f", s.commands_per_fixation) << " |\n";
  }
  return out.str();
}

std::string trialsCsv(const DepthExperimentResult& result) {
  std::ostringstream out;
  out << "sample,true_cm,pre_cm,reading_cm,sigma_cm,seed_depth_cm,converged,on_target,frames,time_"
         "s,"
         "moves_pan,moves_tilt,moves_left,moves_right,fixations,failure\n";
  for (const DepthTrial& t : result.trials) {
    const FixationResult& r = t.result;
    out << t.sample + 1 << "," << cm(t.true_mm, "%.1f") << ","
        << (t.pre_mm ? cm(*t.pre_mm, "%.1f") : "") << ","
        << (r.depth_mm ? cm(*r.depth_mm, "%.4f") : "") << ","
        << (r.sigma_mm ? cm(*r.sigma_mm, "%.4f") : "") << ","
        << (r.seed_depth_mm ? cm(*r.seed_depth_mm, "%.4f") : "") << "," << (r.converged ? 1 : 0)
        << "," << (r.on_target ? 1 : 0) << "," << r.frames << "," << format("%.4f", r.time_s);
    for (auto m : r.moves) out << "," << m;
    // Failures are fixed phrases without commas or quotes.
    out << "," << r.fixations << "," << r.failure << "\n";
  }
  return out.str();
}

std::string summaryCsv(const DepthSummary& s) {
  std::ostringstream out;
  out << "true_cm,n,failures,mean_cm,std_cm,seed_mean_cm,seed_std_cm,floor_pixel_cm,floor_servo_cm,"
         "floor_cm,mean_commands,mean_time_s\n";
  for (const DistanceSummary& d : s.distances) {
    out << cm(d.true_mm, "%.1f") << "," << d.stats_mm.n << "," << d.failures << ","
        << (d.stats_mm.n ? cm(d.stats_mm.mean, "%.4f") : "") << ","
        << (d.stats_mm.n ? cm(d.stats_mm.std, "%.4f") : "") << ","
        << (d.seed ? format("%.1f", d.seed->printed_mean_cm) : "") << ","
        << (d.seed ? format("%.1f", d.seed->printed_std_cm) : "") << ","
        << cm(d.floor.pixel_mm, "%.4f") << "," << cm(d.floor.servo_mm, "%.4f") << ","
        << cm(d.floor.total_mm, "%.4f") << "," << format("%.2f", d.mean_commands) << ","
        << format("%.4f", d.mean_time_s) << "\n";
  }
  return out.str();
}

json summaryJson(const DepthSummary& s) {
  json distances = json::array();
  for (const DistanceSummary& d : s.distances) {
    json readings = json::array();
    for (const auto& r : d.readings_mm) readings.push_back(optionalJson(r));
    json seed = nullptr;
    if (d.seed) {
      seed = {{"samples_cm", d.seed->samples_cm},
              {"mean_cm", d.seed->printed_mean_cm},
              {"std_cm", d.seed->printed_std_cm}};
    }
    distances.push_back(
        {{"true_mm", d.true_mm},
         {"readings_mm", readings},
         {"n", d.stats_mm.n},
         {"failures", d.failures},
         {"mean_mm", d.stats_mm.n ? json(d.stats_mm.mean) : json(nullptr)},
         {"std_mm", d.stats_mm.n ? json(d.stats_mm.std) : json(nullptr)},
         {"floor_mm",
          {{"pixel", d.floor.pixel_mm}, {"servo", d.floor.servo_mm}, {"total", d.floor.total_mm}}},
         {"mean_commands", d.mean_commands},
         {"mean_time_s", d.mean_time_s},
         {"seed", seed}});
  }
  return {
      {"mode", s.mode},
      {"baseline_mm", s.baseline_mm},
      {"label", s.label},
      {"reading", s.rule},
      {"samples", s.samples},
      {"equation_5_1_cm", s.equation_5_1_cm},
      {"mean_relative_error", s.mean_relative_error},
      {"readings", s.readings},
      {"failures", s.failures},
      {"commands_per_fixation", s.commands_per_fixation},
      {"mean_time_s", s.mean_time_s},
      {"max_time_s", s.max_time_s},
      {"seed_table", s.seed ? json(s.seed->table) : json(nullptr)},
      {"seed_figure_5_1_cm", s.seed && s.seed_list ? json(s.seed->figure_5_1_cm) : json(nullptr)},
      {"seed_equation_5_1_cm", optionalJson(s.seed_equation_5_1_cm)},
      {"seed_mean_relative_error", optionalJson(s.seed_mean_relative_error)},
      {"distances", distances}};
}

json trialJson(const DepthTrial& t) {
  json trial = {{"sample", t.sample + 1},
                {"true_mm", t.true_mm},
                {"pre_mm", optionalJson(t.pre_mm)},
                {"result", fixationJson(t.result)}};
  if (t.pre_mm) trial["pre"] = fixationJson(t.pre);
  return trial;
}

json resultJson(const DepthExperimentResult& result, const DepthSummary& summary) {
  json trials = json::array();
  for (const DepthTrial& t : result.trials) trials.push_back(trialJson(t));
  std::vector<double> distances = result.options.distances_mm;
  return {{"protocol", "depth"},
          {"options",
           {{"mode", result.options.mode},
            {"distances_mm", distances},
            {"samples", result.options.samples},
            {"max_frames", result.options.limits.max_frames},
            {"read_frames", result.options.limits.read_frames}}},
          {"complete", result.complete},
          {"error", result.error.empty() ? json(nullptr) : json(result.error)},
          {"elapsed_s", result.elapsed_s},
          {"missed_statuses", result.missed_statuses},
          {"summary", summaryJson(summary)},
          {"trials", trials}};
}

}  // namespace vergence::experiment

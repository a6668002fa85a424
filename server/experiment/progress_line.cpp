// Text progress bars for the command-line runner.
#include "vergence/experiment/progress_line.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace vergence::experiment {

std::string clockText(std::optional<double> seconds) {
  if (!seconds || !std::isfinite(*seconds) || *seconds < 0) return "--:--";
  const long total = std::lround(*seconds);
  char text[32];
  if (total >= 3600) {
    std::snprintf(text, sizeof text, "%ld:%02ld:%02ld", total / 3600, (total / 60) % 60,
                  total % 60);
  } else {
    std::snprintf(text, sizeof text, "%ld:%02ld", total / 60, total % 60);
  }
  return text;
}

std::string progressLine(const DepthProgress& p, int samples, const std::string& run,
                         int bar_width) {
  const double share =
      p.trials_total ? static_cast<double>(p.trials_done) / static_cast<double>(p.trials_total) : 0;
  const int filled = std::clamp(static_cast<int>(share * bar_width), 0, bar_width);
  std::string line = "[" + std::string(static_cast<std::size_t>(filled), '#') +
                     std::string(static_cast<std::size_t>(bar_width - filled), '.') + "]";
  char text[160];
  std::snprintf(text, sizeof text, " %3.0f%%  ", 100 * share);
  line += text;
  line += run;
  if (p.phase == "done" || p.phase == "ended") {
    line += "  " + p.phase + " in " + clockText(p.elapsed_s);
    return line;
  }
  if (p.phase == "starting") return line + "  starting";
  std::snprintf(text, sizeof text, "  sample %d/%d  %.0f cm  ", p.sample + 1, samples,
                p.distance_mm / 10.0);
  line += text;
  line += p.phase + "  ETA " + clockText(p.eta_s);
  return line;
}

}  // namespace vergence::experiment

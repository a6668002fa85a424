// The seed's depth experiment, run on the simulated rig.
#include "vergence/loop/experiment.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

namespace vergence::loop {

std::vector<double> seedDistancesMm() {
  std::vector<double> d;
  for (int cm = 15; cm <= 50; cm += 5) d.push_back(cm * 10.0);
  for (int cm = 60; cm <= 150; cm += 10) d.push_back(cm * 10.0);
  return d;
}

namespace {

std::array<std::uint64_t, 4> moveCounts(const LoopStatus& s) {
  return {s.servos[0].moves, s.servos[1].moves, s.servos[2].moves, s.servos[3].moves};
}

}  // namespace

FixationResult fixateOn(ControlLoop& loop, rig::SimulationControl& simulation,
                        const cv::Vec3d& target_mm, int max_frames, int read_frames) {
  const LoopStatus before = loop.status();
  simulation.placeTarget(target_mm);
  FixationResult result;
  int converged_frames = 0;
  // The first frame after the move is a new observation: the old fixation's flag is stale.
  for (int frame = 1; frame <= max_frames; ++frame) {
    if (!loop.step(1.0)) continue;
    const LoopStatus s = loop.status();
    if (!s.converged || frame == 1) {
      converged_frames = 0;
      continue;
    }
    if (converged_frames == 0) result.frames = frame;
    if (++converged_frames > read_frames) {
      result.converged = true;
      result.depth_mm = s.depth_mm;
      break;
    }
  }
  const LoopStatus after = loop.status();
  const auto a = moveCounts(after), b = moveCounts(before);
  for (int i = 0; i < 4; ++i) result.moves[i] = a[i] - b[i];
  result.fixations = after.fixations - before.fixations;
  return result;
}

DepthExperimentResult runDepthExperiment(ControlLoop& loop, rig::SimulationControl& simulation,
                                         const DepthExperimentOptions& options) {
  DepthExperimentResult out;
  out.distances_mm = options.distances_mm;
  out.trials.resize(options.distances_mm.size());
  const std::size_t n = options.distances_mm.size();
  double relative_sum = 0, frames_sum = 0;
  int readings = 0;
  for (int sample = 0; sample < options.samples; ++sample) {
    for (std::size_t i = 0; i < n; ++i) {
      // Dissimilar previous fixation: the reversed list's distance (15 cm after 150 cm).
      const double previous = options.distances_mm[n - 1 - i];
      const double distance = options.distances_mm[i];
      if (std::abs(previous - distance) >= 1.0) {
        fixateOn(loop, simulation, {0, 0, previous}, options.max_frames, 0);
      }
      DepthTrial trial{distance, fixateOn(loop, simulation, {0, 0, distance}, options.max_frames,
                                          options.read_frames)};
      if (!trial.result.converged || !trial.result.depth_mm) {
        ++out.failures;
      } else {
        relative_sum += std::abs(*trial.result.depth_mm - distance) / distance;
        frames_sum += trial.result.frames;
        out.max_frames_to_converge = std::max(out.max_frames_to_converge, trial.result.frames);
        ++readings;
      }
      out.trials[i].push_back(trial);
    }
  }
  double eq51 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    double sum = 0;
    int count = 0;
    for (const auto& t : out.trials[i]) {
      if (t.result.depth_mm) {
        sum += *t.result.depth_mm;
        ++count;
      }
    }
    // A distance without any reading counts as wholly wrong (the true distance).
    eq51 += count ? std::abs(sum / count - out.distances_mm[i]) : out.distances_mm[i];
  }
  out.equation_5_1_cm = eq51 / static_cast<double>(std::max<std::size_t>(1, n)) / 10.0;
  out.mean_relative_error = readings ? relative_sum / readings : 1.0;
  out.mean_frames_to_converge = readings ? frames_sum / readings : 0;
  return out;
}

std::string DepthExperimentResult::table() const {
  std::string text = "  cm |";
  const std::size_t samples = trials.empty() ? 0 : trials[0].size();
  for (std::size_t s = 0; s < samples; ++s) text += "  sample " + std::to_string(s + 1) + " |";
  text += "    mean | std dev | frames\n";
  char cell[64];
  for (std::size_t i = 0; i < distances_mm.size(); ++i) {
    std::snprintf(cell, sizeof cell, "%4.0f |", distances_mm[i] / 10);
    text += cell;
    std::vector<double> cm;
    int frames = 0;
    for (const auto& t : trials[i]) {
      if (t.result.depth_mm) {
        cm.push_back(*t.result.depth_mm / 10);
        std::snprintf(cell, sizeof cell, " %9.3f |", cm.back());
      } else {
        std::snprintf(cell, sizeof cell, " %9s |", "failed");
      }
      frames = std::max(frames, t.result.frames);
      text += cell;
    }
    const double mean = cm.empty() ? 0 : std::accumulate(cm.begin(), cm.end(), 0.0) / cm.size();
    double var = 0;
    for (double v : cm) var += (v - mean) * (v - mean);
    const double sd = cm.size() > 1 ? std::sqrt(var / (cm.size() - 1)) : 0;
    std::snprintf(cell, sizeof cell, " %7.2f | %7.3f | %6d\n", mean, sd, frames);
    text += cell;
  }
  std::snprintf(cell, sizeof cell, "equation 5.1: %.3f cm, mean relative error: %.3f %%", equation_5_1_cm,
                100 * mean_relative_error);
  text += cell;
  std::snprintf(cell, sizeof cell, ", failed: %d, frames to converge mean %.1f max %d\n", failures,
                mean_frames_to_converge, max_frames_to_converge);
  text += cell;
  return text;
}

}  // namespace vergence::loop

// The seed's depth protocol, run against whatever observes and places.
#include "vergence/experiment/depth_experiment.hpp"

#include <algorithm>
#include <chrono>

#include "vergence/control/controller_factory.hpp"

namespace vergence::experiment {

namespace {

using WallClock = std::chrono::steady_clock;

double secondsSince(WallClock::time_point start) {
  return std::chrono::duration<double>(WallClock::now() - start).count();
}

FixationResult fixateAt(Bench& bench, const DepthExperimentOptions& options, double distance_mm,
                        int read_frames, std::stop_token stop) {
  bench.observer.drain();
  FixationWatch watch;
  watch.before = bench.observer.latest();
  if (!bench.placer.place({0, 0, distance_mm}, stop)) {
    FixationResult stopped;
    stopped.failure = "stopped";
    stopped.aborted = true;
    return stopped;
  }
  watch.placed_at_s = bench.clock.now();
  watch.rule = readingRuleFor(options.mode);
  watch.mode = options.mode;
  watch.limits = options.limits;
  watch.limits.read_frames = read_frames;
  if (watch.rule == ReadingRule::AfterFixation &&
      bench.loop.runtimeParameters().control.geometric_trigger == GeometricTrigger::OnCommand) {
    // The seed's space key: one fixation per placement.
    watch.on_first_fresh_frame = [&bench] { bench.loop.fixate(); };
  }
  return watchFixation(bench.observer, watch, stop);
}

}  // namespace

std::string optionsProblem(const DepthExperimentOptions& options) {
  const auto modes = control::controllerModes();
  if (std::find(modes.begin(), modes.end(), options.mode) == modes.end() ||
      options.mode == "manual") {
    std::string valid;
    for (const auto& m : modes) {
      if (m != "manual") valid += (valid.empty() ? "" : ", ") + m;
    }
    return "mode \"" + options.mode + "\" is not an automatic mode (" + valid + ")";
  }
  if (options.samples < 1 || options.samples > 50) return "samples must be 1 to 50";
  if (std::string why = distancesProblem(options.distances_mm); !why.empty())
    return "distances: " + why;
  const FixationLimits& l = options.limits;
  if (l.max_frames < 1 || l.max_frames > 100000) return "max_frames must be 1 to 100000";
  if (l.read_frames < 0 || l.read_frames > 100) return "read_frames must be 0 to 100";
  return {};
}

DepthExperimentResult runDepthExperiment(Bench& bench, const DepthExperimentOptions& options,
                                         std::stop_token stop, const DepthCallbacks& callbacks) {
  DepthExperimentResult out;
  out.options = options;
  const auto start = WallClock::now();
  const std::size_t n = options.distances_mm.size();
  DepthProgress progress;
  progress.trials_total = n * static_cast<std::size_t>(std::max(0, options.samples));
  const auto report = [&](const std::string& phase) {
    progress.phase = phase;
    progress.elapsed_s = secondsSince(start);
    if (progress.trials_done > 0 && progress.trials_done < progress.trials_total) {
      progress.eta_s = progress.elapsed_s / static_cast<double>(progress.trials_done) *
                       static_cast<double>(progress.trials_total - progress.trials_done);
    } else if (progress.trials_done == progress.trials_total) {
      progress.eta_s = 0;
    }
    if (callbacks.progress) callbacks.progress(progress);
  };
  const auto finish = [&](std::string error) {
    out.error = std::move(error);
    out.complete = out.error.empty();
    out.elapsed_s = secondsSince(start);
    out.missed_statuses = bench.observer.missed();
    report(out.complete ? "done" : "ended");
    return out;
  };
  if (std::string why = optionsProblem(options); !why.empty()) return finish(why);
  report("starting");
  if (std::string why = switchMode(bench.loop, bench.observer, options.mode, stop); !why.empty()) {
    return finish(why);
  }
  for (int sample = 0; sample < options.samples; ++sample) {
    for (std::size_t i = 0; i < n; ++i) {
      DepthTrial trial;
      trial.sample = sample;
      trial.index = i;
      trial.true_mm = options.distances_mm[i];
      trial.pre_mm = prePositionMm(options.distances_mm, i);
      progress.sample = sample;
      progress.distance_mm = trial.true_mm;
      if (trial.pre_mm) {
        report("pre-position");
        trial.pre = fixateAt(bench, options, *trial.pre_mm, 0, stop);
        if (trial.pre.aborted) return finish(trial.pre.failure);
      }
      report("measuring");
      trial.result = fixateAt(bench, options, trial.true_mm, options.limits.read_frames, stop);
      if (trial.result.aborted) return finish(trial.result.failure);
      out.trials.push_back(trial);
      ++progress.trials_done;
      if (callbacks.trial) callbacks.trial(trial);
    }
  }
  return finish({});
}

}  // namespace vergence::experiment

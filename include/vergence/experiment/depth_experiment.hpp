// The seed's depth experiment (chapter 4) as a runner: for each sample, each distance of the
// list; the target first at the pre-position (protocol.hpp), then at the test distance, straight
// ahead; the mode's reading (fixation.hpp). The same code runs stepped (command line, tests)
// and beside the live loop (the server), through a LoopObserver and a TargetPlacer.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <stop_token>
#include <string>
#include <vector>

#include "vergence/experiment/fixation.hpp"
#include "vergence/experiment/loop_observer.hpp"
#include "vergence/experiment/protocol.hpp"
#include "vergence/experiment/target_placer.hpp"
#include "vergence/loop/control_loop.hpp"
#include "vergence/rig/clock.hpp"

namespace vergence::experiment {

struct DepthExperimentOptions {
  std::string mode = "geometric";
  std::vector<double> distances_mm = seedDistancesMm();
  int samples = 5;
  FixationLimits limits;
};

// Empty when the options can run, else what is wrong, naming the option.
std::string optionsProblem(const DepthExperimentOptions& options);

struct DepthTrial {
  int sample = 0;         // from 0
  std::size_t index = 0;  // into the distance list
  double true_mm = 0;
  std::optional<double> pre_mm;  // where the target stood first (none: from the last sample)
  FixationResult pre;
  FixationResult result;
};

struct DepthProgress {
  std::size_t trials_done = 0;
  std::size_t trials_total = 0;
  int sample = 0;          // the one in progress, from 0
  double distance_mm = 0;  // its test distance
  std::string phase;       // starting | pre-position | measuring | done
  double elapsed_s = 0;    // wall clock
  std::optional<double> eta_s;
};

struct DepthExperimentResult {
  DepthExperimentOptions options;
  std::vector<DepthTrial> trials;  // in the order they ran
  bool complete = false;
  std::string error;     // why it ended early
  double elapsed_s = 0;  // wall clock
  std::uint64_t missed_statuses = 0;
};

// What the runner works with; all borrowed.
struct Bench {
  loop::ControlLoop& loop;
  LoopObserver& observer;
  TargetPlacer& placer;
  const rig::Clock& clock;  // the rig's: frame exposure times are on it
};

struct DepthCallbacks {
  std::function<void(const DepthProgress&)> progress;
  std::function<void(const DepthTrial&)> trial;
};

// Switches the loop to the mode, runs the protocol and returns every trial; a stop, a mode
// switched by someone else or cameras that stop delivering end it early (error says which).
DepthExperimentResult runDepthExperiment(Bench& bench, const DepthExperimentOptions& options,
                                         std::stop_token stop = {},
                                         const DepthCallbacks& callbacks = {});

}  // namespace vergence::experiment

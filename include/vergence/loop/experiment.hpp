// The seed's depth experiment (chapter 4) on a simulated rig, reusable by tests and tools:
// the target straight ahead at each distance, reached from a dissimilar previous fixation
// (the list reversed), several samples, scored by equation 5.1 and the mean relative error.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "vergence/loop/control_loop.hpp"
#include "vergence/rig/simulation_control.hpp"

namespace vergence::loop {

// 15 to 50 cm in 5 cm steps, then 60 to 150 cm in 10 cm steps: the seed's 18 distances.
std::vector<double> seedDistancesMm();

struct FixationResult {
  bool converged = false;
  int frames = 0;                       // stereo frames from placing the target to convergence
  std::optional<double> depth_mm;       // the reading once converged
  std::array<std::uint64_t, 4> moves{}; // commands per joint during the fixation
  std::uint64_t fixations = 0;          // geometric fixation commands
};

// Places the target and steps the loop until it has converged on it (and `read_frames` more
// converged frames, so the reading averages them); `max_frames` bounds the wait.
FixationResult fixateOn(ControlLoop& loop, rig::SimulationControl& simulation,
                        const cv::Vec3d& target_mm, int max_frames = 300, int read_frames = 4);

struct DepthExperimentOptions {
  std::vector<double> distances_mm = seedDistancesMm();
  int samples = 5;
  int max_frames = 300;
  int read_frames = 4;
};

struct DepthTrial {
  double true_mm = 0;
  FixationResult result;
};

struct DepthExperimentResult {
  std::vector<double> distances_mm;
  std::vector<std::vector<DepthTrial>> trials;  // [distance][sample]
  double equation_5_1_cm = 0;     // mean over distances of |mean reading - true| (cm)
  double mean_relative_error = 0; // over all samples of |reading - true| / true
  int failures = 0;               // fixations that never converged or gave no reading
  int max_frames_to_converge = 0;
  double mean_frames_to_converge = 0;
  // The seed's table layout: distance, samples, mean, standard deviation (cm).
  std::string table() const;
};

DepthExperimentResult runDepthExperiment(ControlLoop& loop, rig::SimulationControl& simulation,
                                         const DepthExperimentOptions& options = {});

}  // namespace vergence::loop

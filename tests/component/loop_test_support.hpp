// A control loop on the simulated rig in stepped mode, for the loop's component tests.
#pragma once

#include "vergence/build_paths.hpp"
#include <memory>

#include "vergence/config/config.hpp"
#include "vergence/loop/control_loop.hpp"
#include "vergence/sim/simulated_rig.hpp"

namespace vergence::loop::testing {

inline Config steppedConfig(double baseline_mm = 100, const std::string& mode = "geometric") {
  Config config;
  config.rig.baseline_mm = baseline_mm;
  config.control.mode = mode;
  config.sim.realtime = false;
  config.sim.profile = "ideal";
  config.sim.target.motion = SimMotion::Fixed;
  config.sim.target.position_mm = {0, 0, 600};
  config.sim.face_image = std::string(VERGENCE_TEST_DATA_DIR) + "/astronaut-head.png";
  return config;
}

// The tests' moving face: a figure-eight of 300 x 150 mm about (0, 0, 600) at `speed_mm_s`.
inline SimTargetConfig figureEightAt600(double speed_mm_s = 100) {
  SimTargetConfig motion;
  motion.motion = SimMotion::FigureEight;
  motion.position_mm = {0, 0, 600};
  motion.width_mm = 300;
  motion.height_mm = 150;
  motion.speed_mm_s = speed_mm_s;
  return motion;
}

struct SimLoop {
  explicit SimLoop(const Config& c)
      : config(c), rig(sim::makeSimulatedRig(c)), loop(config, *rig, nullptr) {}
  Config config;
  std::unique_ptr<sim::SimulatedRig> rig;
  ControlLoop loop;
};

}  // namespace vergence::loop::testing

// A property: whatever sequence of commands the loop is given (seeded, bounded random
// sequences of jogs, looks, mode changes, runtime parameter patches, recenters, fixations and
// target moves, extreme values among them), no pulse outside a joint's configured limits is
// ever encoded. Checked at the byte level: every byte the simulated Maestro received is
// decoded with the codec the device itself uses, on a stepped simulated rig.
#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <random>

#include "component/faulty_rigs.hpp"
#include "loop_test_support.hpp"

namespace vergence::loop {
namespace {

using vergence::testing::TargetLog;

struct Harness {
  explicit Harness(const Config& c) : sim(c), log(sim.rig->simulatedServos().maestro()) {}
  testing::SimLoop sim;
  TargetLog log;
  std::vector<std::string> refused;  // results other than ok, for the record
};

double pick(std::mt19937& random, std::initializer_list<double> extremes, double low, double high) {
  std::uniform_int_distribution<int> which(0, static_cast<int>(extremes.size()));
  const int i = which(random);
  if (i < static_cast<int>(extremes.size())) return *(extremes.begin() + i);
  return std::uniform_real_distribution<double>(low, high)(random);
}

constexpr double kHuge = 1e12;
const double kTiny = std::numeric_limits<double>::denorm_min();

void note(Harness& h, const CommandResult& result) {
  if (!result.isOk()) h.refused.push_back(result.error);
}

// The operations a sequence draws from. Calibration (samples, solve, delete) belongs here
// too once it lands: one more entry, and the property must hold through it.
struct Operation {
  const char* name;
  std::function<void(Harness&, std::mt19937&)> run;
};

const std::vector<Operation>& operations() {
  static const std::vector<Operation> ops = {
      {"jog",
       [](Harness& h, std::mt19937& r) {
         const Joint joint = kAllJoints[std::uniform_int_distribution<int>(0, 3)(r)];
         note(h, h.sim.loop.jog(
                     joint, pick(r, {-kHuge, kHuge, -180, 180, -0.01, 0.01, 0, kTiny}, -60, 60)));
       }},
      {"look at a point",
       [](Harness& h, std::mt19937& r) {
         const double x = pick(r, {-kHuge, kHuge, 0}, -2000, 2000);
         const double y = pick(r, {-kHuge, kHuge, 0}, -2000, 2000);
         const double z = pick(r, {kTiny, 1e-3, 1, kHuge}, 10, 5000);
         note(h, h.sim.loop.lookAt({x, y, z}));
       }},
      {"look at a pixel",
       [](Harness& h, std::mt19937& r) {
         const auto eye = std::uniform_int_distribution<int>(0, 1)(r) ? geometry::Eye::Right
                                                                      : geometry::Eye::Left;
         const double w = h.sim.config.cameras.width, ht = h.sim.config.cameras.height;
         const cv::Point2d pixel{pick(r, {0, w}, 0, w), pick(r, {0, ht}, 0, ht)};
         std::optional<double> depth;
         if (std::uniform_int_distribution<int>(0, 2)(r) > 0)
           depth = pick(r, {kTiny, 1e-3, kHuge}, 50, 5000);
         note(h, h.sim.loop.lookAtPixel(eye, pixel, depth));
       }},
      {"mode",
       [](Harness& h, std::mt19937& r) {
         const auto modes = ControlLoop::modes();
         note(h, h.sim.loop.setMode(
                     modes[std::uniform_int_distribution<std::size_t>(0, modes.size() - 1)(r)]));
       }},
      {"runtime parameters",
       [](Harness& h, std::mt19937& r) {
         RuntimeParameters p = h.sim.loop.runtimeParameters();
         p.baseline_mm = pick(r, {1, 10000, 0.5}, 20, 400);
         p.hfov_deg = pick(r, {1.01, 178.9, 200}, 30, 120);
         p.control.gradual_gain_qus_per_px = pick(r, {0.001, 100}, 0.1, 10);
         p.control.converge_tolerance_px = pick(r, {0.05, 100}, 0.5, 5);
         p.control.settle_margin_s = pick(r, {0}, 0, 0.1);
         const auto modes = ControlLoop::modes();
         p.control.mode = modes[std::uniform_int_distribution<std::size_t>(0, modes.size() - 1)(r)];
         p.control.geometric_trigger = std::uniform_int_distribution<int>(0, 1)(r)
                                           ? GeometricTrigger::OnCommand
                                           : GeometricTrigger::Continuous;
         note(h, h.sim.loop.setRuntimeParameters(p));
       }},
      {"recenter", [](Harness& h, std::mt19937&) { note(h, h.sim.loop.recenter()); }},
      {"fixate", [](Harness& h, std::mt19937&) { note(h, h.sim.loop.fixate()); }},
      {"move the face",
       [](Harness& h, std::mt19937& r) {
         h.sim.rig->placeTarget({pick(r, {-800, 800}, -400, 400), pick(r, {-600, 600}, -300, 300),
                                 pick(r, {120, 3000}, 150, 1500)});
       }},
  };
  return ops;
}

// Joint limits that differ per joint and are narrower than the Maestro's own range, so that a
// pulse past them would show (the Maestro's own clamp cannot hide it: the bytes are checked).
Config narrowConfig(unsigned seed) {
  Config config = testing::steppedConfig(100, "manual");
  config.sim.seed = seed;
  // Small frames: the property is about the command path, and a full-frame face search of a
  // large frame (the head looking away) is what would take the time.
  config.cameras.width = 160;
  config.cameras.height = 120;
  const std::array<std::array<int, 2>, 4> limits{
      {{4500, 7200}, {5000, 6800}, {5200, 6600}, {5400, 7600}}};
  for (Joint joint : kAllJoints) {
    JointConfig& j = config.servos.joint(joint);
    j.min_qus = limits[static_cast<int>(joint)][0];
    j.max_qus = limits[static_cast<int>(joint)][1];
    j.deadband_qus = seed % 2 ? 40 : 0;  // overshoot-and-return moves near the limits
  }
  if (seed % 3 == 1) {
    config.servos.model = MaestroModel::Mini12;  // Set Multiple Targets
    config.servos.protocol = MaestroProtocol::Pololu;
  }
  if (seed % 3 == 2) config.sim.profile = "seed-like";
  return config;
}

class PulseLimitsProperty : public ::testing::TestWithParam<unsigned> {};

TEST_P(PulseLimitsProperty, NoSequenceOfCommandsEncodesAPulseOutsideTheJointLimits) {
  const unsigned seed = GetParam();
  const Config config = narrowConfig(seed);
  Harness h(config);
  std::mt19937 random(seed);
  const auto& ops = operations();
  std::vector<int> used(ops.size(), 0);
  // Every joint to both ends first, so that the limits are reached whatever the draw.
  ASSERT_TRUE(h.sim.loop.setMode("manual").isOk());
  for (Joint joint : kAllJoints) {
    for (double delta : {kHuge, -kHuge}) {
      ASSERT_TRUE(h.sim.loop.jog(joint, delta).isOk());
      h.sim.loop.step(1.0);
    }
  }
  constexpr int kOperations = 90;
  for (int n = 0; n < kOperations; ++n) {
    const std::size_t i = std::uniform_int_distribution<std::size_t>(0, ops.size() - 1)(random);
    ops[i].run(h, random);
    ++used[i];
    for (int f = std::uniform_int_distribution<int>(0, 3)(random); f > 0; --f) h.sim.loop.step(1.0);
  }

  const auto targets = h.log.targets();
  EXPECT_EQ(h.log.protocolErrors(), 0u);
  std::array<int, 4> at_min{}, at_max{}, moves{};
  for (const auto& target : targets) {
    const auto joint = std::find_if(kAllJoints.begin(), kAllJoints.end(), [&](Joint j) {
      return config.servos.joint(j).channel == target.channel;
    });
    ASSERT_NE(joint, kAllJoints.end())
        << "a target for channel " << target.channel << ", no joint's";
    const JointConfig& j = config.servos.joint(*joint);
    if (target.value_qus == 0) continue;  // pulses off
    ASSERT_GE(target.value_qus, j.min_qus) << jointName(*joint) << ", seed " << seed;
    ASSERT_LE(target.value_qus, j.max_qus) << jointName(*joint) << ", seed " << seed;
    const int k = static_cast<int>(*joint);
    ++moves[k];
    at_min[k] += target.value_qus == j.min_qus;
    at_max[k] += target.value_qus == j.max_qus;
  }
  // The sequence did reach the limits (so a pulse beyond them would have been caught).
  for (Joint joint : kAllJoints) {
    const int k = static_cast<int>(joint);
    EXPECT_GT(moves[k], 10) << jointName(joint);
    EXPECT_GT(at_min[k] + at_max[k], 0) << jointName(joint) << " never reached a limit";
  }
  for (std::size_t i = 0; i < ops.size(); ++i)
    EXPECT_GT(used[i], 0) << ops[i].name << " never drawn";
}

INSTANTIATE_TEST_SUITE_P(Seeds, PulseLimitsProperty, ::testing::Values(1u, 2u, 3u));

}  // namespace
}  // namespace vergence::loop

// A camera source that fails and comes back: the loop keeps running (steps report no frame,
// nothing throws, commands still work), says which source is down, and fixates again after.
#include <gtest/gtest.h>

#include "loop_test_support.hpp"
#include "vergence/experiment/fixation.hpp"

namespace vergence::loop {
namespace {

using experiment::FixationResult;
using experiment::fixateOn;

// The simulated pair behind a switch: while "unplugged" its frames are lost (time goes on).
class UnpluggableCameras final : public rig::StereoCamera {
 public:
  explicit UnpluggableCameras(rig::StereoCamera& inner) : inner_(inner) {}
  std::optional<rig::StereoFrame> next(double timeout_s) override {
    auto frame = inner_.next(timeout_s);
    if (unplugged) return std::nullopt;
    return frame;
  }
  rig::StereoCameraStatus status() const override {
    rig::StereoCameraStatus s = inner_.status();
    if (unplugged) {
      s.right.ok = false;
      s.right.error = "sim: unplugged by the test";
    }
    return s;
  }
  int width() const override { return inner_.width(); }
  int height() const override { return inner_.height(); }
  void setLatencyS(int eye, std::optional<double> latency_s) override { inner_.setLatencyS(eye, latency_s); }
  bool unplugged = false;

 private:
  rig::StereoCamera& inner_;
};

class UnpluggableRig final : public rig::Rig {
 public:
  explicit UnpluggableRig(sim::SimulatedRig& inner) : inner_(inner), cameras_(inner.cameras()) {}
  rig::Clock& clock() override { return inner_.clock(); }
  rig::StereoCamera& cameras() override { return cameras_; }
  rig::ServoController& servos() override { return inner_.servos(); }
  rig::SimulationControl* simulation() override { return &inner_; }
  UnpluggableCameras& switchable() { return cameras_; }

 private:
  sim::SimulatedRig& inner_;
  UnpluggableCameras cameras_;
};

TEST(LoopSourceFailure, KeepsRunningWhileASourceIsDownAndFixatesWhenItIsBack) {
  const Config config = testing::steppedConfig(100, "geometric");
  auto sim = sim::makeSimulatedRig(config);
  UnpluggableRig rig(*sim);
  ControlLoop loop(config, rig, nullptr);
  ASSERT_TRUE(fixateOn(loop, *sim, {0, 0, 500}).converged);
  const std::uint64_t frames_before = loop.status().frame;

  rig.switchable().unplugged = true;
  sim->placeTarget({0, 0, 900});
  for (int i = 0; i < 20; ++i) EXPECT_FALSE(loop.step(0.1));
  const LoopStatus down = loop.status();
  EXPECT_EQ(down.frame, frames_before);  // nothing processed, nothing invented
  EXPECT_FALSE(down.cameras.right.ok);
  EXPECT_NE(down.cameras.right.error.find("unplugged"), std::string::npos);
  EXPECT_TRUE(loop.setMode("manual").isOk());  // commands still work
  EXPECT_TRUE(loop.setMode("geometric").isOk());

  rig.switchable().unplugged = false;
  const FixationResult back = fixateOn(loop, *sim, {0, 0, 900});
  ASSERT_TRUE(back.converged);
  ASSERT_TRUE(back.depth_mm);
  EXPECT_NEAR(*back.depth_mm, 900, 15);
  EXPECT_TRUE(loop.status().cameras.right.ok);
}

}  // namespace
}  // namespace vergence::loop

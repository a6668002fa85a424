// What the loop hands its frame sink beside each frame (the recorder's frames.jsonl comes from
// it): the predicted horn angles are physical ones, through the calibration in use, the same
// mapping the depth is measured with; the nominal (contract) angle stays in the status only.
#include <gtest/gtest.h>

#include <mutex>
#include <optional>

#include "loop_test_support.hpp"
#include "vergence/geometry/joint_calibration.hpp"
#include "vergence/loop/frame_sink.hpp"

namespace vergence::loop {
namespace {

using testing::steppedConfig;

class LastAnnotations final : public FrameSink {
 public:
  void publish(const rig::StereoFrame&, const Annotations& annotations) override {
    std::lock_guard lock(mutex_);
    last_ = annotations;
  }
  std::optional<Annotations> last() const {
    std::lock_guard lock(mutex_);
    return last_;
  }

 private:
  mutable std::mutex mutex_;
  std::optional<Annotations> last_;
};

// A head whose joints are off by more than a servo step and a jog's rounding: offsets of a
// degree or two and scales a few per cent from one.
geometry::HeadCalibration skewedHead() {
  geometry::HeadCalibration calibration;
  calibration.joints[static_cast<int>(Joint::Pan)] = {1.5, 1.04};
  calibration.joints[static_cast<int>(Joint::Tilt)] = {-0.8, 0.97};
  calibration.joints[static_cast<int>(Joint::Left)] = {0.9, 1.06};
  calibration.joints[static_cast<int>(Joint::Right)] = {-1.2, 0.95};
  return calibration;
}

TEST(LoopAnnotations, PredictedAnglesUseTheCalibrationTheDepthUses) {
  const Config config = steppedConfig(100, "manual");
  auto rig = sim::makeSimulatedRig(config);
  LastAnnotations sink;
  ControlLoop loop(config, *rig, &sink);
  const geometry::HeadCalibration calibration = skewedHead();
  loop.setCalibration(calibration);
  // Away from neutral, so the scales matter as well as the offsets.
  ASSERT_TRUE(loop.jog(Joint::Pan, 6).isOk());
  ASSERT_TRUE(loop.jog(Joint::Tilt, -4).isOk());
  ASSERT_TRUE(loop.jog(Joint::Left, 5).isOk());
  ASSERT_TRUE(loop.jog(Joint::Right, 3).isOk());
  // Long enough (3 s of the stepped clock) for the motion model to put every horn at rest.
  for (int i = 0; i < 90; ++i) ASSERT_TRUE(loop.step(1.0));

  const auto annotations = sink.last();
  ASSERT_TRUE(annotations);
  const LoopStatus status = loop.status();
  for (Joint joint : kAllJoints) {
    const int i = static_cast<int>(joint);
    const JointConfig& servo = config.servos.joint(joint);
    const int target = annotations->targets_qus[i];
    ASSERT_EQ(target, status.servos[i].position_qus);
    const double physical = geometry::physicalAngle(servo, calibration.joints[i], target);
    EXPECT_NEAR(annotations->predicted_deg[i], physical, 1e-9) << "joint " << i;
    EXPECT_NEAR(annotations->predicted_deg[i], status.servos[i].calibrated_angle_deg, 1e-9)
        << "joint " << i << ": not the status's calibrated angle";
    // The nominal angle is more than a degree away for every joint here: a prediction through
    // the configuration's mapping cannot pass the checks above.
    EXPECT_GT(std::abs(geometry::positionToAngle(servo, target) - physical), 0.5) << "joint " << i;
  }
}

}  // namespace
}  // namespace vergence::loop

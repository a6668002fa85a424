// A recording played back as the rig: its frames as the cameras ("replay:DIR"), simulated
// servos as a dry run, the wall clock in real time or a simulated one when stepped. The loop
// starts where the recorded head was, so its first decisions are made from the recorded pose.
#pragma once

#include <memory>
#include <optional>

#include "vergence/config/config.hpp"
#include "vergence/rig/clock.hpp"
#include "vergence/rig/recording.hpp"
#include "vergence/rig/replay_stereo_camera.hpp"
#include "vergence/rig/rig.hpp"

namespace vergence::app {

class ReplayRig final : public rig::Rig {
 public:
  // Throws ConfigError naming cameras.left when the folder is not a readable recording.
  explicit ReplayRig(const Config& config);
  ~ReplayRig() override;

  rig::Clock& clock() override { return *clock_; }
  rig::StereoCamera& cameras() override { return *cameras_; }
  rig::ServoController& servos() override { return *servos_; }
  std::optional<rig::JointPositions> initialPositions() const override;

  const rig::Recording& recording() const { return *recording_; }
  const rig::ReplayStereoCamera& replay() const { return *cameras_; }

 private:
  std::shared_ptr<const rig::Recording> recording_;
  std::unique_ptr<rig::SteadyClock> steady_clock_;
  std::unique_ptr<rig::SimulatedClock> simulated_clock_;
  rig::Clock* clock_ = nullptr;
  std::unique_ptr<rig::ServoController> servos_;
  std::unique_ptr<rig::ReplayStereoCamera> cameras_;
};

// The recording a "replay:DIR" configuration names, opened and checked; throws ConfigError
// "cameras.left: ..." naming what is wrong with it. Nothing for other sources.
std::shared_ptr<const rig::Recording> openReplayedRecording(const Config& config);

}  // namespace vergence::app

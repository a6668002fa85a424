// A recording as the rig, servos as a dry run (see replay_rig.hpp).
#include "vergence/app/replay_rig.hpp"

#include "vergence/config/config_loader.hpp"
#include "vergence/rig/servo_writer.hpp"
#include "vergence/sim/simulated_servo_controller.hpp"

namespace vergence::app {

std::shared_ptr<const rig::Recording> openReplayedRecording(const Config& config) {
  const auto folder = replayFolder(config.cameras.left);
  if (!folder) return nullptr;
  try {
    return rig::Recording::open(*folder);
  } catch (const rig::RecordingError& e) {
    throw ConfigError("cameras.left: \"" + config.cameras.left +
                      "\" is not a recording this server can play: " + e.what());
  }
}

ReplayRig::ReplayRig(const Config& config) : recording_(openReplayedRecording(config)) {
  if (!recording_)
    throw ConfigError("cameras.left: \"" + config.cameras.left + "\" is not replay:DIR");
  const rig::ReplayOptions options{config.recordings.replay_realtime,
                                   config.recordings.replay_loop};
  if (options.realtime) {
    steady_clock_ = std::make_unique<rig::SteadyClock>();
    clock_ = steady_clock_.get();
  } else {
    simulated_clock_ = std::make_unique<rig::SimulatedClock>();
    clock_ = simulated_clock_.get();
  }
  // The simulated rig's way: stepped, the writer works on the loop's thread (the clock stands
  // still while a command is written); in real time it has its thread and the watchdog.
  rig::ServoWriterOptions writer;
  writer.threaded = options.realtime;
  writer.watchdog_s = options.realtime ? rig::ServoWriter::watchdogLimitS(config.cameras.fps) : 0.0;
  servos_ = std::make_unique<rig::ServoWriter>(
      std::make_unique<sim::SimulatedServoController>(
          config.servos, *clock_, std::vector<sim::ServoPhysicsParams>{}, /*dry_run=*/true),
      config.servos, *clock_, writer);
  cameras_ = std::make_unique<rig::ReplayStereoCamera>(recording_, config.cameras.left, *clock_,
                                                       simulated_clock_.get(), options);
}

ReplayRig::~ReplayRig() = default;

std::optional<rig::JointPositions> ReplayRig::initialPositions() const {
  const rig::JointPositions& first = recording_->frames().front().targets_qus;
  for (int qus : first) {
    if (qus == 0) return std::nullopt;  // pulses were off: nothing known about the pose
  }
  return first;
}

}  // namespace vergence::app

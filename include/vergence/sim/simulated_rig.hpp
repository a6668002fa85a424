// The whole simulated head behind the same interfaces as the hardware: a simulated Maestro
// fed the real codec's bytes, two rendered cameras looking at a face in a room, the target's
// motion, and the error profile that makes the physical head differ from its configuration.
#pragma once

#include <memory>

#include "vergence/config/config.hpp"
#include "vergence/rig/clock.hpp"
#include "vergence/rig/rig.hpp"
#include "vergence/rig/servo_writer.hpp"
#include "vergence/rig/simulation_control.hpp"
#include "vergence/sim/error_profile.hpp"
#include "vergence/sim/maestro_pty.hpp"
#include "vergence/sim/scene_renderer.hpp"
#include "vergence/sim/simulated_servo_controller.hpp"
#include "vergence/sim/simulated_stereo_camera.hpp"
#include "vergence/sim/target_motion.hpp"

namespace vergence::sim {

class SimulatedRig final : public rig::Rig, public rig::SimulationControl {
 public:
  // Throws std::runtime_error / std::invalid_argument naming the key that is wrong.
  explicit SimulatedRig(const Config& config);
  ~SimulatedRig() override;
  SimulatedRig(const SimulatedRig&) = delete;
  SimulatedRig& operator=(const SimulatedRig&) = delete;

  rig::Clock& clock() override { return *clock_; }
  rig::StereoCamera& cameras() override { return *cameras_; }
  rig::ServoController& servos() override { return *writer_; }
  rig::SimulationControl* simulation() override { return this; }

  rig::SimulationState simulationState() const override;
  void placeTarget(const cv::Vec3d& position_mm) override;
  void setTargetMotion(const SimTargetConfig& motion) override;

  // Ground truth beyond the interface, for tests and experiments.
  geometry::HeadAngles physicalAngles(double time_s) const;
  geometry::HeadAngles commandedAngles() const;
  const ErrorProfile& profile() const { return profile_; }
  const SceneRenderer& renderer() const { return *renderer_; }
  // The simulated device behind the writer: its Maestro is the physical head.
  SimulatedServoController& simulatedServos() { return *servos_; }
  rig::ServoWriter& writer() { return *writer_; }
  SimulatedStereoCamera& simulatedCameras() { return *cameras_; }
  bool stepped() const { return simulated_clock_ != nullptr; }

 private:
  Config config_;
  ErrorProfile profile_;
  std::unique_ptr<rig::SimulatedClock> simulated_clock_;  // stepped mode
  std::unique_ptr<rig::SteadyClock> steady_clock_;        // real time
  rig::Clock* clock_ = nullptr;
  SimulatedServoController* servos_ = nullptr;  // owned by writer_
  std::unique_ptr<rig::ServoWriter> writer_;
  std::unique_ptr<TargetMotion> target_;
  std::shared_ptr<const SceneRenderer> renderer_;
  std::unique_ptr<SimulatedStereoCamera> cameras_;  // its thread reads all of the above
  std::unique_ptr<MaestroPty> pty_;                  // sim.maestro_pty; goes first
};

std::unique_ptr<SimulatedRig> makeSimulatedRig(const Config& config);

// sim.face_image resolved: empty means tests/data/astronaut-head.png in the source tree.
std::string faceImagePath(const SimConfig& sim);

}  // namespace vergence::sim

// The simulated rig's servo controller: it encodes every command with the Maestro codec and
// feeds the bytes to a SimulatedMaestro it owns, so the loop drives the same byte stream a real
// head would get. Targets are clamped to the joints' limits exactly as the real driver does.
#pragma once

#include <memory>
#include <mutex>
#include <vector>

#include "vergence/config/config.hpp"
#include "vergence/rig/clock.hpp"
#include "vergence/rig/servo_device.hpp"
#include "vergence/sim/servo_physics.hpp"
#include "vergence/sim/simulated_maestro.hpp"

namespace vergence::sim {

class SimulatedServoController final : public rig::ServoDevice {
 public:
  // Channel physics from the joints' config (qus_per_degree, servo_speed_deg_s, deadband_qus,
  // horn and pulse starting at neutral); unused channels get defaults.
  static std::vector<ServoPhysicsParams> channelParams(const ServosConfig& config);

  // `channels` empty: channelParams(config). `dry_run`: real cameras, simulated servos (the
  // status says so; the commands still reach the simulated Maestro).
  SimulatedServoController(const ServosConfig& config, const rig::Clock& clock,
                           std::vector<ServoPhysicsParams> channels = {}, bool dry_run = false);

  bool setTargets(const rig::JointPositions& targets_qus) override;
  bool relax() override;
  std::optional<int> position(Joint joint) override;
  std::optional<bool> moving() override;
  rig::JointPositions lastTargets() const override;
  rig::ServoControllerStatus status() const override;

  // Get Errors through the codec.
  std::optional<std::uint16_t> readErrors() override;

  // The physical side, for the renderer: hornPosition(channel) is where a horn really is.
  SimulatedMaestro& maestro() { return *maestro_; }
  const SimulatedMaestro& maestro() const { return *maestro_; }
  const ServosConfig& config() const { return config_; }

 private:
  std::vector<std::uint8_t> transact(const std::vector<std::uint8_t>& bytes);

  ServosConfig config_;
  std::unique_ptr<SimulatedMaestro> maestro_;
  mutable std::mutex mutex_;
  rig::JointPositions last_targets_{};
  rig::ServoControllerStatus status_;
};

}  // namespace vergence::sim

// Real cameras with a real Maestro, or a dry run with simulated servos.
#include "vergence/app/hardware_rig.hpp"

#include "vergence/maestro/maestro_servo_controller.hpp"
#include "vergence/rig/opencv_stereo_camera.hpp"
#include "vergence/rig/servo_writer.hpp"
#include "vergence/sim/simulated_servo_controller.hpp"

namespace vergence::app {

HardwareRig::HardwareRig(const Config& config) {
  std::unique_ptr<rig::ServoDevice> device;
  if (config.simulatedServos()) {
    device = std::make_unique<sim::SimulatedServoController>(
        config.servos, clock_, std::vector<sim::ServoPhysicsParams>{}, /*dry_run=*/true);
  } else {
    // The driver opens the port now, and if that fails keeps retrying; the status says why.
    device = std::make_unique<maestro::MaestroServoController>(config.servos, clock_);
  }
  rig::ServoWriterOptions writer;
  writer.watchdog_s = rig::ServoWriter::watchdogLimitS(config.cameras.fps);
  servos_ = std::make_unique<rig::ServoWriter>(std::move(device), config.servos, clock_, writer);
  cameras_ = std::make_unique<rig::OpenCvStereoCamera>(config.cameras, clock_);
}

HardwareRig::~HardwareRig() = default;

}  // namespace vergence::app

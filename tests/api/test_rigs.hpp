// Rigs for the error paths, made by wrapping the simulated one: one that looks like hardware
// (no simulation control, so /api/sim is 404) and one whose cameras never deliver (503).
#pragma once

#include <chrono>
#include <memory>
#include <thread>

#include "vergence/app/rig_factory.hpp"
#include "vergence/rig/rig.hpp"

namespace vergence::testing {

class HardwareLookingRig : public rig::Rig {
 public:
  explicit HardwareLookingRig(const Config& config) : inner_(app::makeRig(config)) {}
  rig::Clock& clock() override { return inner_->clock(); }
  rig::StereoCamera& cameras() override { return inner_->cameras(); }
  rig::ServoController& servos() override { return inner_->servos(); }
  rig::SimulationControl* simulation() override { return nullptr; }
  // What the server cannot see: the test plays the operator who moves the face.
  rig::SimulationControl& hiddenSimulation() { return *inner_->simulation(); }

 private:
  std::unique_ptr<rig::Rig> inner_;
};

class UnpluggedCameras : public rig::StereoCamera {
 public:
  std::optional<rig::StereoFrame> next(double timeout_s) override {
    std::this_thread::sleep_for(std::chrono::duration<double>(std::min(timeout_s, 0.02)));
    return std::nullopt;
  }
  rig::StereoCameraStatus status() const override {
    rig::StereoCameraStatus status;
    for (auto [state, device] : {std::pair{&status.left, "/dev/video8"}, std::pair{&status.right, "/dev/video9"}}) {
      state->source = device;
      state->error = "unplugged";
      state->reopen_attempts = 1;
    }
    return status;
  }
  int width() const override { return 320; }
  int height() const override { return 240; }
  void setLatencyS(int, std::optional<double>) override {}  // never delivers: no timing to correct
};

class UnpluggedRig : public rig::Rig {
 public:
  explicit UnpluggedRig(const Config& config) : inner_(app::makeRig(config)) {}
  rig::Clock& clock() override { return inner_->clock(); }
  rig::StereoCamera& cameras() override { return cameras_; }
  rig::ServoController& servos() override { return inner_->servos(); }

 private:
  std::unique_ptr<rig::Rig> inner_;
  UnpluggedCameras cameras_;
};

}  // namespace vergence::testing

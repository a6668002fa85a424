// Rigs for the error paths, made by wrapping the simulated one: one that looks like hardware
// (no simulation control, so /api/sim is 404) and one whose cameras never deliver (503).
#pragma once

#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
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
    for (auto [camera, source] : {std::pair{&status.left, "/dev/video8"}, std::pair{&status.right, "/dev/video9"}}) {
      camera->source = source;
      camera->ok = false;
      camera->error = "unplugged";
      camera->reopen_attempts = 1;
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

// The simulated cameras, but a pair only when the test lets one through: a stream then carries
// exactly the frames the test decides, however fast or slow the machine is.
class GatedCameras : public rig::StereoCamera {
 public:
  explicit GatedCameras(rig::StereoCamera& inner) : inner_(inner) {}
  void release(int pairs = 1) {
    std::lock_guard lock(mutex_);
    permits_ += pairs;
    changed_.notify_all();
  }
  std::optional<rig::StereoFrame> next(double timeout_s) override {
    {
      std::unique_lock lock(mutex_);
      if (!changed_.wait_for(lock, std::chrono::duration<double>(timeout_s), [this] { return permits_ > 0; })) {
        return std::nullopt;
      }
      --permits_;
    }
    auto pair = inner_.next(std::max(timeout_s, 5.0));
    if (!pair) release();  // the permit was not used
    return pair;
  }
  rig::StereoCameraStatus status() const override { return inner_.status(); }
  int width() const override { return inner_.width(); }
  int height() const override { return inner_.height(); }
  void setLatencyS(int eye, std::optional<double> latency_s) override { inner_.setLatencyS(eye, latency_s); }

 private:
  rig::StereoCamera& inner_;
  std::mutex mutex_;
  std::condition_variable changed_;
  int permits_ = 0;
};

class GatedRig : public rig::Rig {
 public:
  explicit GatedRig(const Config& config) : inner_(app::makeRig(config)), cameras_(inner_->cameras()) {}
  GatedCameras& gate() { return cameras_; }
  rig::Clock& clock() override { return inner_->clock(); }
  rig::StereoCamera& cameras() override { return cameras_; }
  rig::ServoController& servos() override { return inner_->servos(); }
  rig::SimulationControl* simulation() override { return inner_->simulation(); }

 private:
  std::unique_ptr<rig::Rig> inner_;
  GatedCameras cameras_;
};

}  // namespace vergence::testing

// Simulated heads with faults on command, for the loop's fault tests: cameras that block (a
// hung device) or throw (a broken component) a given number of frames from now, a log of the
// targets the simulated Maestro received (decoded from its bytes), and PtyMaestroRig: the
// stepped SimulatedRig's own Maestro (the one its cameras render from) served on a
// pseudo-terminal, driven through the real termios driver behind a ServoWriter thread.
#pragma once

#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <condition_variable>
#include <filesystem>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "component/serial_pty_peer.hpp"
#include "vergence/maestro/command_decoder.hpp"
#include "vergence/maestro/maestro_servo_controller.hpp"
#include "vergence/rig/rig.hpp"
#include "vergence/rig/servo_writer.hpp"
#include "vergence/sim/simulated_rig.hpp"

namespace vergence::testing {

// A SimulatedMaestro on the master side of a pty, as vergence-sim-maestro serves one.
class MaestroPtyServer {
 public:
  MaestroPtyServer(const std::filesystem::path& link, sim::SimulatedMaestro& maestro)
      : link_(link), maestro_(maestro) {
    termios raw{};
    ::cfmakeraw(&raw);
    char name[256] = {};
    if (::openpty(&master_, &slave_, name, &raw, nullptr) != 0)
      throw std::runtime_error("openpty failed");
    std::filesystem::remove(link_);
    std::filesystem::create_symlink(name, link_);
    thread_ = std::jthread([this](std::stop_token stop) { run(stop); });
  }
  ~MaestroPtyServer() {
    thread_.request_stop();
    thread_.join();
    ::close(master_);
    ::close(slave_);
    std::error_code ignored;
    std::filesystem::remove(link_, ignored);
  }
  MaestroPtyServer(const MaestroPtyServer&) = delete;
  MaestroPtyServer& operator=(const MaestroPtyServer&) = delete;

 private:
  void run(std::stop_token stop) {
    std::vector<std::uint8_t> buffer(256);
    while (!stop.stop_requested()) {
      pollfd p{master_, POLLIN, 0};
      if (::poll(&p, 1, 20) <= 0 || !(p.revents & POLLIN)) continue;
      const ssize_t n = ::read(master_, buffer.data(), buffer.size());
      if (n <= 0) continue;
      const auto reply = maestro_.receive(std::span(buffer.data(), static_cast<std::size_t>(n)));
      if (!reply.empty() && ::write(master_, reply.data(), reply.size()) < 0) continue;
    }
  }

  std::filesystem::path link_;
  sim::SimulatedMaestro& maestro_;
  int master_ = -1, slave_ = -1;
  std::jthread thread_;
};

// The camera pair with faults on command. `blockAfter(n)`: the n-th next() from now (0: the
// very next) blocks until release(); `throwAfter(n, what)`: it throws std::runtime_error.
class FaultyCameras final : public rig::StereoCamera {
 public:
  explicit FaultyCameras(rig::StereoCamera& inner) : inner_(inner) {}
  ~FaultyCameras() override { release(); }

  std::optional<rig::StereoFrame> next(double timeout_s) override {
    {
      std::unique_lock lock(mutex_);
      if (throw_in_ >= 0 && throw_in_-- == 0) throw std::runtime_error(what_);
      if (block_in_ >= 0 && block_in_-- == 0) {
        blocked_ = true;
        changed_.notify_all();
        changed_.wait(lock, [&] { return !blocked_; });
      }
      ++calls_;
    }
    return inner_.next(timeout_s);
  }
  rig::StereoCameraStatus status() const override { return inner_.status(); }
  int width() const override { return inner_.width(); }
  int height() const override { return inner_.height(); }
  void setLatencyS(int eye, std::optional<double> latency_s) override { inner_.setLatencyS(eye, latency_s); }

  void blockAfter(int frames) {
    std::lock_guard lock(mutex_);
    block_in_ = frames;
  }
  void throwAfter(int frames, std::string what) {
    std::lock_guard lock(mutex_);
    throw_in_ = frames;
    what_ = std::move(what);
  }
  // Waits (bounded) until a next() is blocked.
  bool waitBlocked() {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, std::chrono::seconds(20), [&] { return blocked_; });
  }
  void release() {
    std::lock_guard lock(mutex_);
    blocked_ = false;
    block_in_ = -1;
    changed_.notify_all();
  }
  std::uint64_t calls() const {
    std::lock_guard lock(mutex_);
    return calls_;
  }

 private:
  rig::StereoCamera& inner_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  int block_in_ = -1, throw_in_ = -1;
  bool blocked_ = false;
  std::string what_;
  std::uint64_t calls_ = 0;
};

// Every Set Target the simulated Maestro received, decoded from the bytes on its side.
class TargetLog {
 public:
  explicit TargetLog(sim::SimulatedMaestro& maestro) : maestro_(maestro) {
    maestro_.setByteObserver([this](std::span<const std::uint8_t> bytes) {
      std::lock_guard lock(mutex_);
      for (const auto& command : decoder_.feed(bytes)) {
        if (command.command == maestro::Command::SetTarget) {
          targets_.push_back({command.channel, command.values[0]});
        } else if (command.command == maestro::Command::SetMultipleTargets) {
          for (std::size_t i = 0; i < command.values.size(); ++i)
            targets_.push_back({command.channel + static_cast<int>(i), command.values[i]});
        }
      }
    });
  }
  ~TargetLog() { maestro_.setByteObserver({}); }
  struct Target {
    int channel = 0;
    int value_qus = 0;
  };
  std::vector<Target> targets() const {
    std::lock_guard lock(mutex_);
    return targets_;
  }
  std::uint64_t protocolErrors() const {
    std::lock_guard lock(mutex_);
    return decoder_.protocolErrors();
  }

 private:
  sim::SimulatedMaestro& maestro_;
  mutable std::mutex mutex_;
  maestro::CommandDecoder decoder_;
  std::vector<Target> targets_;
};

// A simulated rig (its own servo writer) with faulty cameras.
class FaultySimRig final : public rig::Rig {
 public:
  explicit FaultySimRig(const Config& config)
      : sim_(sim::makeSimulatedRig(config)), cameras_(sim_->cameras()) {}
  ~FaultySimRig() override { cameras_.release(); }
  rig::Clock& clock() override { return sim_->clock(); }
  rig::StereoCamera& cameras() override { return cameras_; }
  rig::ServoController& servos() override { return sim_->servos(); }
  rig::SimulationControl* simulation() override { return sim_.get(); }
  sim::SimulatedRig& sim() { return *sim_; }
  FaultyCameras& faults() { return cameras_; }

 private:
  std::unique_ptr<sim::SimulatedRig> sim_;
  FaultyCameras cameras_;
};

class PtyMaestroRig final : public rig::Rig {
 public:
  // `config` describes a stepped simulated rig; its servos are reached through a pty.
  explicit PtyMaestroRig(const Config& config, rig::ServoWriterOptions options = {})
      : sim_(sim::makeSimulatedRig(config)),
        cameras_(sim_->cameras()),
        server_(dir_.path() / "ttyMaestro", sim_->simulatedServos().maestro()) {
    ServosConfig servos = config.servos;
    servos.device = (dir_.path() / "ttyMaestro").string();
    servos.read_timeout_ms = 5000;
    auto device = std::make_unique<maestro::MaestroServoController>(servos, sim_->clock());
    writer_ = std::make_unique<rig::ServoWriter>(std::move(device), servos, sim_->clock(), options);
  }
  ~PtyMaestroRig() override {
    cameras_.release();
    writer_.reset();
  }

  rig::Clock& clock() override { return sim_->clock(); }
  rig::StereoCamera& cameras() override { return cameras_; }
  rig::ServoController& servos() override { return *writer_; }
  rig::SimulationControl* simulation() override { return sim_.get(); }

  sim::SimulatedRig& sim() { return *sim_; }
  sim::SimulatedMaestro& maestro() { return sim_->simulatedServos().maestro(); }
  rig::SimulatedClock& simulatedClock() {
    return dynamic_cast<rig::SimulatedClock&>(sim_->clock());
  }
  rig::ServoWriter& writer() { return *writer_; }
  FaultyCameras& faults() { return cameras_; }

 private:
  TempDir dir_;
  std::unique_ptr<sim::SimulatedRig> sim_;
  FaultyCameras cameras_;
  MaestroPtyServer server_;
  std::unique_ptr<rig::ServoWriter> writer_;
};

}  // namespace vergence::testing

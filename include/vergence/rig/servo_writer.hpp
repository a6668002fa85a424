// The servo writer: any ServoDevice behind a thread of its own, so the loop never waits on a
// serial write, a reply or a reopen. The loop hands over targets and returns at once; the
// writer sends the newest (targets that were overtaken before it got to them are dropped),
// reads the pulses back when asked, polls Get Errors about once a second (which is also what
// reopens a vanished device, with the device's backoff), and keeps a watchdog on the loop.
//
// The watchdog, as Klipper's max_duration: a loop that has not shown it is alive for
// watchdog_s stops moving the head. Sending nothing new is not enough: a Maestro with speed
// or acceleration limits is still ramping its pulses toward the last targets, possibly for
// seconds. So the writer reads the pulses (Get Position) and sends them back as the targets,
// which stops every ramp where it is, and publishes them as a held PositionReadback so the loop,
// when it comes back, knows where the head really is. The first sign of life recovers.
//
// Threads: setTargets, requestReadback, takeReadback, loopAlive, loopStopped: the loop thread.
// status, lastTargets: any thread. withDevice: a stop sequence (blocks). The device itself is
// used by the writer thread only, or by withDevice's action while the writer waits.
#pragma once

#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <stop_token>
#include <thread>

#include "vergence/config/config.hpp"
#include "vergence/rig/clock.hpp"
#include "vergence/rig/servo_controller.hpp"
#include "vergence/rig/servo_device.hpp"
#include "vergence/rig/thread_guard.hpp"

namespace vergence::rig {

struct ServoWriterOptions {
  // false: no thread; each call does the due work at once on the caller's thread. For the
  // stepped simulation, whose clock stands still while a command is written (so a thread
  // would only make the moment a target lands depend on scheduling).
  bool threaded = true;
  double error_poll_s = 1.0;  // Get Errors this often, rig clock
  double watchdog_s = 0;      // 0: no watchdog; the rigs use watchdogLimitS(cameras.fps)
  double wake_s = 0.02;       // the thread looks at the clock this often when nothing arrives
};

class ServoWriter final : public ServoController {
 public:
  ServoWriter(std::unique_ptr<ServoDevice> device, const ServosConfig& config, const Clock& clock,
              ServoWriterOptions options = {});
  ~ServoWriter() override;
  ServoWriter(const ServoWriter&) = delete;
  ServoWriter& operator=(const ServoWriter&) = delete;

  bool setTargets(const JointPositions& targets_qus) override;
  JointPositions lastTargets() const override;
  void requestReadback() override;
  std::optional<PositionReadback> takeReadback() override;
  void loopAlive() override;
  void loopStopped() override;
  ServoControllerStatus status() const override;
  void withDevice(const std::function<void(ServoDevice&)>& action) override;

  // Waits until everything handed over is written and every read-back asked for is done, or
  // `max_wait_s` (real time) has passed; true when idle. For tests and the stepped harness.
  bool waitIdle(double max_wait_s = 10.0);

  // servos.* has no key for it: 500 ms or three frame periods, whichever is longer.
  static double watchdogLimitS(double camera_fps);

 private:
  struct Work {
    bool trip = false;
    std::optional<JointPositions> targets;
    bool readback = false;
    bool poll_errors = false;
  };
  void serve(std::stop_token stop);
  void serviceOnce();
  Work takeWorkLocked(double now);
  bool workReadyLocked() const;
  void aliveLocked(double now, bool arm);
  void hold();
  std::optional<JointPositions> readPositions();

  std::unique_ptr<ServoDevice> device_;
  ServosConfig config_;
  const Clock& clock_;
  ServoWriterOptions options_;

  mutable std::mutex mutex_;  // everything below up to device_mutex_
  std::condition_variable_any wake_;
  std::condition_variable_any idle_;
  std::optional<JointPositions> pending_;
  JointPositions last_handed_{};
  bool readback_wanted_ = false;
  std::optional<PositionReadback> readback_;
  bool busy_ = false;
  bool armed_ = false;
  bool tripped_ = false;
  double last_alive_s_ = 0;
  double next_error_poll_s_ = 0;
  std::uint64_t handed_ = 0, coalesced_ = 0, readbacks_ = 0, trips_ = 0;

  std::mutex device_mutex_;  // one user of the device at a time
  FailureLog failures_;
  std::jthread thread_;  // last: it uses everything above
};

}  // namespace vergence::rig

// The servo writer thread: newest targets out, read-backs, Get Errors, the loop's watchdog.
#include "vergence/rig/servo_writer.hpp"

#include <algorithm>
#include <sstream>
#include <utility>

#include "vergence/log/log.hpp"
#include "vergence/maestro/target_encoding.hpp"

namespace vergence::rig {

namespace {

std::string positionsText(const JointPositions& p) {
  std::ostringstream out;
  for (Joint joint : kAllJoints) {
    out << (joint == Joint::Pan ? "" : ", ") << jointName(joint) << ' '
        << p[static_cast<int>(joint)];
  }
  return out.str();
}

}  // namespace

double ServoWriter::watchdogLimitS(double camera_fps) {
  return camera_fps > 0 ? std::max(0.5, 3.0 / camera_fps) : 0.5;
}

ServoWriter::ServoWriter(std::unique_ptr<ServoDevice> device, const ServosConfig& config,
                         const Clock& clock, ServoWriterOptions options)
    : device_(std::move(device)),
      config_(config),
      clock_(clock),
      options_(options),
      last_handed_(device_->lastTargets()),
      next_error_poll_s_(clock.now()),
      failures_("servo writer (" + config.device + ")") {
  if (!options_.threaded) return;
  thread_ = std::jthread([this](std::stop_token stop) {
    runRestarting(
        stop, failures_, RestartPolicy{0.1, 5.0}, [this](std::stop_token s) { serve(s); },
        [this](const std::string&) {
          std::lock_guard lock(mutex_);
          busy_ = false;  // the round that threw is over
          readback_wanted_ = false;
          idle_.notify_all();
        });
  });
}

ServoWriter::~ServoWriter() {
  thread_.request_stop();
  wake_.notify_all();
}

void ServoWriter::aliveLocked(double now, bool arm) {
  if (tripped_) {
    tripped_ = false;
    std::ostringstream line;
    line << "the loop is back after " << now - last_alive_s_ << " s; the head follows it again";
    log::info("servo watchdog", line.str());
  }
  if (arm) armed_ = options_.watchdog_s > 0;
  last_alive_s_ = now;
}

bool ServoWriter::setTargets(const JointPositions& targets_qus) {
  const JointPositions clamped = maestro::clampTargets(config_, targets_qus);
  {
    std::lock_guard lock(mutex_);
    if (pending_) ++coalesced_;
    pending_ = clamped;
    last_handed_ = clamped;
    ++handed_;
    aliveLocked(clock_.now(), false);  // the first cycle (a full-frame search) is not over yet
  }
  wake_.notify_all();
  if (!options_.threaded) serviceOnce();
  return device_->status().connected;
}

JointPositions ServoWriter::lastTargets() const {
  std::lock_guard lock(mutex_);
  return last_handed_;
}

void ServoWriter::requestReadback() {
  {
    std::lock_guard lock(mutex_);
    readback_wanted_ = true;
  }
  wake_.notify_all();
  if (!options_.threaded) serviceOnce();
}

std::optional<PositionReadback> ServoWriter::takeReadback() {
  std::lock_guard lock(mutex_);
  std::optional<PositionReadback> readback = std::move(readback_);
  readback_.reset();
  return readback;
}

void ServoWriter::loopAlive() {
  {
    std::lock_guard lock(mutex_);
    aliveLocked(clock_.now(), true);
  }
  if (!options_.threaded) serviceOnce();  // the Get Errors poll, when due
}

void ServoWriter::loopStopped() {
  std::lock_guard lock(mutex_);
  armed_ = false;
  tripped_ = false;
}

bool ServoWriter::workReadyLocked() const {
  return !tripped_ && (pending_ || readback_wanted_);
}

ServoWriter::Work ServoWriter::takeWorkLocked(double now) {
  Work work;
  if (armed_ && !tripped_ && now - last_alive_s_ > options_.watchdog_s) {
    tripped_ = true;
    ++trips_;
    work.trip = true;
    pending_.reset();  // written after a hang, a target would be stale
    readback_wanted_ = false;
  }
  if (!tripped_) {
    work.targets = std::exchange(pending_, std::nullopt);
    work.readback = std::exchange(readback_wanted_, false);
  }
  work.poll_errors = now >= next_error_poll_s_;
  if (work.poll_errors) next_error_poll_s_ = now + options_.error_poll_s;
  busy_ = work.trip || work.targets || work.readback || work.poll_errors;
  return work;
}

std::optional<JointPositions> ServoWriter::readPositions() {
  JointPositions positions{};
  for (Joint joint : kAllJoints) {
    const auto pulse = device_->position(joint);
    if (!pulse) return std::nullopt;
    positions[static_cast<int>(joint)] = *pulse;
  }
  return positions;
}

// The loop went silent: stop every ramp where it is (see the header), or, when the device does
// not answer, at least send nothing new.
void ServoWriter::hold() {
  const double silent = clock_.now() - last_alive_s_;
  const auto pulses = readPositions();
  std::ostringstream line;
  line << "the loop has not completed a cycle for " << silent << " s (limit " << options_.watchdog_s
       << " s): "
       << (pulses ? "holding the head at " + positionsText(*pulses)
                  : std::string("the pulses cannot be read; sending nothing new"));
  log::warn("servo watchdog", line.str());
  if (!pulses) return;
  {
    // On record before the hold goes out: whoever sees the held targets finds the read-back.
    std::lock_guard lock(mutex_);
    readback_ = PositionReadback{last_handed_, *pulses, true, clock_.now()};
    ++readbacks_;
  }
  device_->setTargets(*pulses);
}

void ServoWriter::serviceOnce() {
  Work work;
  {
    std::lock_guard lock(mutex_);
    work = takeWorkLocked(clock_.now());
    if (!busy_) return;
  }
  // Whatever happens below, the round ends (busy_ false) so waitIdle and withDevice go on.
  struct EndRound {
    ServoWriter& writer;
    ~EndRound() {
      std::lock_guard lock(writer.mutex_);
      writer.busy_ = false;
      writer.idle_.notify_all();
    }
  } end_round{*this};
  std::lock_guard device_lock(device_mutex_);
  if (work.trip) hold();
  if (work.targets) device_->setTargets(*work.targets);
  if (work.readback) {
    bool newer = false;
    {
      std::lock_guard lock(mutex_);
      newer = pending_.has_value();  // overtaken while we got here: read back those instead
      if (newer) readback_wanted_ = true;
    }
    if (!newer) {
      const JointPositions for_targets = device_->lastTargets();
      if (const auto pulses = readPositions()) {
        std::lock_guard lock(mutex_);
        readback_ = PositionReadback{for_targets, *pulses, false, clock_.now()};
        ++readbacks_;
      }
    }
  }
  if (work.poll_errors) device_->readErrors();
}

void ServoWriter::serve(std::stop_token stop) {
  while (!stop.stop_requested()) {
    {
      std::unique_lock lock(mutex_);
      wake_.wait_for(lock, stop, std::chrono::duration<double>(options_.wake_s),
                     [this] { return workReadyLocked(); });
    }
    if (stop.stop_requested()) return;
    serviceOnce();
  }
}

void ServoWriter::withDevice(const std::function<void(ServoDevice&)>& action) {
  std::lock_guard device_lock(device_mutex_);
  {
    std::lock_guard lock(mutex_);
    if (pending_) ++coalesced_;
    pending_.reset();
    readback_wanted_ = false;
  }
  action(*device_);
  std::lock_guard lock(mutex_);
  last_handed_ = device_->lastTargets();
}

bool ServoWriter::waitIdle(double max_wait_s) {
  if (!options_.threaded) return true;
  std::unique_lock lock(mutex_);
  return idle_.wait_for(lock, std::chrono::duration<double>(max_wait_s),
                        [this] { return !busy_ && !workReadyLocked(); });
}

ServoControllerStatus ServoWriter::status() const {
  ServoControllerStatus status = device_->status();
  const FailureRecord failures = failures_.snapshot();
  status.writer_failures = failures.count;
  status.writer_last_failure = failures.last;
  std::lock_guard lock(mutex_);
  status.targets_handed = handed_;
  status.targets_coalesced = coalesced_;
  status.readbacks = readbacks_;
  status.watchdog_limit_s = options_.watchdog_s;
  status.watchdog_tripped = tripped_;
  status.watchdog_trips = trips_;
  status.loop_silent_s = armed_ ? std::max(0.0, clock_.now() - last_alive_s_) : 0.0;
  return status;
}

}  // namespace vergence::rig

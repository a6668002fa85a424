// Time for the loop and the rig: the wall clock for hardware and real-time simulation, a
// simulated clock that only moves when the stepped simulation advances it.
#pragma once

#include <atomic>
#include <memory>

namespace vergence::rig {

class Clock {
 public:
  virtual ~Clock() = default;
  // Seconds since an arbitrary epoch, monotonic.
  virtual double now() const = 0;
  // Wait until `time` on this clock; a simulated clock returns at once (time is its own).
  virtual void sleepUntil(double time) const = 0;
};

class SteadyClock final : public Clock {
 public:
  double now() const override;
  void sleepUntil(double time) const override;
};

// Advanced by the stepped simulation, read by everything else.
class SimulatedClock final : public Clock {
 public:
  double now() const override { return now_.load(); }
  void sleepUntil(double) const override {}
  void advance(double seconds) { now_.store(now_.load() + seconds); }
  void set(double time) { now_.store(time); }

 private:
  std::atomic<double> now_{0.0};
};

// Wall-clock seconds (Unix time) minus this clock's time, sampled now: add it to a time on the
// rig's clock to get the wall-clock time mjpg-streamer's X-Timestamp speaks.
double wallClockOffsetS(const Clock& clock);
double wallClockNowS();
// This machine's CLOCK_MONOTONIC minus the rig's clock (0 for SteadyClock on Linux).
double monotonicClockOffsetS(const Clock& clock);

}  // namespace vergence::rig

// The monotonic clock for hardware and real-time simulation, and the wall clock beside it.
#include "vergence/rig/clock.hpp"

#include <time.h>

#include <chrono>
#include <thread>

namespace vergence::rig {

double SteadyClock::now() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void SteadyClock::sleepUntil(double time) const {
  const double wait = time - now();
  if (wait > 0) std::this_thread::sleep_for(std::chrono::duration<double>(wait));
}

double wallClockNowS() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

double wallClockOffsetS(const Clock& clock) {
  return wallClockNowS() - clock.now();
}

double monotonicClockOffsetS(const Clock& clock) {
  timespec now{};
  ::clock_gettime(CLOCK_MONOTONIC, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec) - clock.now();
}

}  // namespace vergence::rig

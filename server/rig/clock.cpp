// The wall clock for hardware and real-time simulation.
#include "vergence/rig/clock.hpp"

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

}  // namespace vergence::rig

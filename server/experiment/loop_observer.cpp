// Stepped and live observers of the loop's statuses.
#include "vergence/experiment/loop_observer.hpp"

namespace vergence::experiment {

SteppedObserver::SteppedObserver(loop::ControlLoop& loop)
    : loop_(loop), subscription_(loop.subscribe(4)) {}

std::optional<loop::StatusFrame> SteppedObserver::next(double timeout_s) {
  if (!loop_.step(timeout_s)) return std::nullopt;
  return subscription_->tryNext();
}

LiveObserver::LiveObserver(loop::ControlLoop& loop, std::size_t capacity)
    : loop_(loop), subscription_(loop.subscribe(capacity)) {}

std::optional<loop::StatusFrame> LiveObserver::next(double timeout_s) {
  return subscription_->next(timeout_s);
}

std::string switchMode(loop::ControlLoop& loop, LoopObserver& observer, const std::string& mode,
                       std::stop_token stop) {
  const loop::CommandResult switched = loop.setMode(mode);
  if (!switched.isOk()) return switched.error + ": " + switched.detail;
  int silent = 0;
  for (int frames = 0; frames < 120;) {
    if (stop.stop_requested()) return "stopped";
    const auto frame = observer.next(1.0);
    if (!frame) {
      if (++silent >= kMaxSilentWaits) return "no frames from the cameras";
      continue;
    }
    silent = 0;
    ++frames;
    if (frame->status.mode == mode) return {};
  }
  return "the loop did not switch to " + mode;
}

void LiveObserver::drain() {
  while (subscription_->tryNext()) {
  }
}

}  // namespace vergence::experiment

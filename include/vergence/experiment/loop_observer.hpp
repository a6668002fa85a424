// How an experiment sees the loop's cycles, one status per stereo frame, in order, without
// caring who runs them. Stepped (the command-line tool, tests): the observer runs each cycle on
// its own thread. Live (the server): the loop's thread runs them and the observer only waits
// on its status subscription, so the two never race for the loop.
#pragma once

#include <memory>
#include <optional>
#include <stop_token>
#include <string>

#include "vergence/loop/control_loop.hpp"
#include "vergence/loop/status_feed.hpp"

namespace vergence::experiment {

// One-second waits without any frame before the cameras count as down. Generous, because a
// loaded machine (or a slow camera) may leave seconds between frames while a full-frame
// search runs.
inline constexpr int kMaxSilentWaits = 30;

class LoopObserver {
 public:
  virtual ~LoopObserver() = default;
  // The next cycle's status; nullopt when none came within `timeout_s` (a source is down).
  virtual std::optional<loop::StatusFrame> next(double timeout_s) = 0;
  // The newest status (before anything happens, to count from).
  virtual loop::LoopStatus latest() const = 0;
  // Forgets statuses not yet read (they show what was before the next placement).
  virtual void drain() {}
  // Statuses the observer missed because it fell behind (live only).
  virtual std::uint64_t missed() const { return 0; }
};

// Runs the loop itself: only while nothing else steps or has started the loop.
class SteppedObserver final : public LoopObserver {
 public:
  explicit SteppedObserver(loop::ControlLoop& loop);
  std::optional<loop::StatusFrame> next(double timeout_s) override;
  loop::LoopStatus latest() const override { return loop_.status(); }

 private:
  loop::ControlLoop& loop_;
  std::shared_ptr<loop::StatusSubscription> subscription_;
};

// Follows a loop that runs on its own thread.
class LiveObserver final : public LoopObserver {
 public:
  explicit LiveObserver(loop::ControlLoop& loop, std::size_t capacity = 512);
  std::optional<loop::StatusFrame> next(double timeout_s) override;
  loop::LoopStatus latest() const override { return loop_.status(); }
  std::uint64_t missed() const override { return subscription_->dropped(); }
  void drain() override;
  // Wakes a waiting next() for good (the experiment is being stopped).
  void close() { subscription_->close(); }

 private:
  loop::ControlLoop& loop_;
  std::shared_ptr<loop::StatusSubscription> subscription_;
};

// Switches the loop's mode and waits (bounded) for a cycle that ran in it: the switch is applied
// between cycles. Empty on success, else why not.
std::string switchMode(loop::ControlLoop& loop, LoopObserver& observer, const std::string& mode,
                       std::stop_token stop = {});

}  // namespace vergence::experiment

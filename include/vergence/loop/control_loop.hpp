// The control thread: capture -> detect -> control -> command, once per stereo frame.
// Readers (HTTP, streams) take snapshots; commands from them are queued (a bounded queue: full,
// a command answers Unavailable) and applied by the loop thread between cycles, so nothing
// outside ever holds the loop's lock across I/O. A failure escaping a cycle is caught at the top
// of the thread: the head stops the configured way (servos.on_exit), the status and the health
// say so, and after a backoff the loop starts again from neutral.
#pragma once

#include <memory>
#include <optional>
#include <stop_token>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "vergence/config/config.hpp"
#include "vergence/geometry/head_calibration.hpp"
#include "vergence/geometry/head_kinematics.hpp"
#include "vergence/loop/frame_sink.hpp"
#include "vergence/loop/loop_status.hpp"
#include "vergence/loop/status_feed.hpp"
#include "vergence/rig/rig.hpp"
#include "vergence/rig/thread_guard.hpp"

namespace vergence::loop {

// Outcome of a command from the API: ok, or why not (HTTP status decided by the caller).
struct CommandResult {
  enum class Code { Ok, BadRequest, Conflict, Unavailable };
  Code code = Code::Ok;
  std::string error;
  std::string detail;
  static CommandResult ok() { return {}; }
  bool isOk() const { return code == Code::Ok; }
};

// Parameters that may change while running (PATCH /api/config), applied between cycles.
struct RuntimeParameters {
  double baseline_mm;
  double hfov_deg;
  ControlConfig control;
  DetectorConfig detector;
};

struct LoopOptions {
  std::size_t max_queued_commands = 64;  // well above a held jog key between two cycles
  rig::RestartPolicy restart{1.0, 30.0, 30.0};
  double idle_timeout_s = 0.2;  // a cycle without a frame: below the watchdog's 0.5 s
};

class ControlLoop {
 public:
  ControlLoop(const Config& config, rig::Rig& rig, FrameSink* sink, LoopOptions options = {});
  ~ControlLoop();
  ControlLoop(const ControlLoop&) = delete;
  ControlLoop& operator=(const ControlLoop&) = delete;

  // Runs cycles on its own thread until stop(); stop() joins it.
  void start();
  void stop();
  // One cycle on the caller's thread (stepped simulation, tests, experiments). False when no
  // stereo frame came within the timeout. A failure here reaches the caller.
  bool step(double timeout_s = 1.0);

  LoopStatus status() const;
  // Every later cycle's status in order, from whichever thread runs the cycles: how a reader
  // (an experiment) follows the live loop without stepping it. `capacity` bounds the backlog.
  std::shared_ptr<StatusSubscription> subscribe(std::size_t capacity = 256);
  // The status after the next processed stereo frame (frame > `after_frame`): waits for the
  // loop's thread when it runs, or steps the loop itself when it does not (stepped simulation,
  // tools). nullopt after `timeout_s` without one (seconds of the rig's clock).
  std::optional<LoopStatus> nextStatus(std::uint64_t after_frame, double timeout_s);
  bool running() const;
  // Cycles run so far (every stereo frame taken, processed or skipped while settling), and a
  // wait for the next one: on the loop's thread, or by stepping (as nextStatus). False after
  // `timeout_s` without one.
  std::uint64_t cycles() const;
  bool nextCycle(std::uint64_t after_cycle, double timeout_s);
  std::vector<DepthSample> depthHistory() const;
  static std::vector<std::string> modes();

  CommandResult setMode(const std::string& mode);
  CommandResult jog(Joint joint, double delta_deg);
  CommandResult recenter();
  CommandResult lookAt(const cv::Vec3d& point_mm);
  // A pixel of one eye at a depth (contract's depth_mm); without one, the current depth.
  CommandResult lookAtPixel(geometry::Eye eye, cv::Point2d pixel, std::optional<double> depth_mm);
  CommandResult fixate();  // one geometric fixation (the seed's space key)
  CommandResult setRuntimeParameters(const RuntimeParameters& parameters);
  // What calibration learnt, applied from the next cycle in every mode (empty: nominal).
  void setCalibration(const geometry::HeadCalibration& calibration);
  RuntimeParameters runtimeParameters() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vergence::loop

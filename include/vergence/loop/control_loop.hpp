// The control thread: capture -> detect -> control -> command, once per stereo frame.
// Readers (HTTP, streams) take snapshots; commands from them are queued and applied by the
// loop thread between cycles, so nothing outside ever holds the loop's lock across I/O.
#pragma once

#include <memory>
#include <optional>
#include <stop_token>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "vergence/config/config.hpp"
#include "vergence/geometry/head_kinematics.hpp"
#include "vergence/loop/frame_sink.hpp"
#include "vergence/loop/loop_status.hpp"
#include "vergence/loop/status_feed.hpp"
#include "vergence/rig/rig.hpp"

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

class ControlLoop {
 public:
  ControlLoop(const Config& config, rig::Rig& rig, FrameSink* sink);
  ~ControlLoop();
  ControlLoop(const ControlLoop&) = delete;
  ControlLoop& operator=(const ControlLoop&) = delete;

  // Runs cycles on its own thread until stop(); stop() joins it.
  void start();
  void stop();
  // One cycle on the caller's thread (stepped simulation, tests, experiments). False when no
  // stereo frame came within the timeout.
  bool step(double timeout_s = 1.0);

  LoopStatus status() const;
  // Every later cycle's status in order, from whichever thread runs the cycles: how a reader
  // (an experiment) follows the live loop without stepping it. `capacity` bounds the backlog.
  std::shared_ptr<StatusSubscription> subscribe(std::size_t capacity = 256);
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
  RuntimeParameters runtimeParameters() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vergence::loop

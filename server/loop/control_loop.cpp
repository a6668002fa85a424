// The control thread: capture -> detect -> control -> command, once per stereo frame.
#include "vergence/loop/control_loop.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cmath>
#include <functional>
#include <mutex>
#include <thread>

#include "vergence/control/aim.hpp"
#include "vergence/control/controller_factory.hpp"
#include "vergence/control/depth_estimator.hpp"
#include "vergence/control/image_motion.hpp"
#include "vergence/control/move_planner.hpp"
#include "vergence/control/settle_model.hpp"
#include "vergence/geometry/joint_mapping.hpp"
#include "vergence/geometry/triangulation.hpp"
#include "vergence/loop/loop_cycle.hpp"
#include "vergence/rig/on_exit.hpp"
#include "vergence/vision/stereo_face_finder.hpp"

namespace vergence::loop {

namespace {

bool finite(const cv::Vec3d& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

CommandResult badRequest(const std::string& error, const std::string& detail) {
  return {CommandResult::Code::BadRequest, error, detail};
}

CommandResult busy(std::size_t queued) {
  return {CommandResult::Code::Unavailable, "control loop busy",
          std::to_string(queued) +
              " commands are already waiting for the control loop (is it stalled? see "
              "/api/health); try again"};
}

CommandResult conflict(const std::string& mode, const std::string& what) {
  return {CommandResult::Code::Conflict, what + " needs manual mode",
          "the head is in " + mode + " mode; PUT /api/mode {\"mode\": \"manual\"} first"};
}

std::string modeList() {
  std::string list;
  for (const auto& m : control::controllerModes()) list += (list.empty() ? "" : ", ") + m;
  return list;
}

CommandResult validateParameters(const RuntimeParameters& p) {
  if (!(std::isfinite(p.baseline_mm) && p.baseline_mm > 0)) {
    return badRequest("bad baseline_mm", "must be a positive number of millimetres");
  }
  if (!(std::isfinite(p.hfov_deg) && p.hfov_deg > 1 && p.hfov_deg < 179)) {
    return badRequest("bad hfov_deg", "must lie between 1 and 179 degrees");
  }
  const ControlConfig& c = p.control;
  if (!control::makeController(c.mode, {})) {
    return badRequest("unknown mode '" + c.mode + "'", "valid modes: " + modeList());
  }
  if (!(std::isfinite(c.gradual_gain_qus_per_px) && c.gradual_gain_qus_per_px > 0) ||
      !(std::isfinite(c.converge_tolerance_px) && c.converge_tolerance_px > 0) ||
      !(std::isfinite(c.settle_margin_s) && c.settle_margin_s >= 0) ||
      !(std::isfinite(c.initial_depth_mm) && c.initial_depth_mm >= 0) ||
      c.lost_after_frames < 1 || c.depth_history < 1) {
    return badRequest("bad control parameter",
                      "gain and tolerance positive, margin and initial depth >= 0, counts >= 1");
  }
  const DetectorConfig& d = p.detector;
  if (!(std::isfinite(d.scale_factor) && d.scale_factor > 1.0) || d.min_neighbors < 0 ||
      d.min_size_px < 1) {
    return badRequest("bad detector parameter",
                      "scale_factor above 1, min_neighbors >= 0, min_size_px >= 1");
  }
  return CommandResult::ok();
}

}  // namespace

class ControlLoop::Impl {
 public:
  Impl(const Config& config, rig::Rig& rig, FrameSink* sink, LoopOptions options)
      : cycle_(config, rig, sink),
        rig_(rig),
        servos_config_(config.servos),
        options_(options),
        mode_(config.control.mode),
        parameters_(parametersOf(config)) {}

  static RuntimeParameters parametersOf(const Config& config) {
    return {config.rig.baseline_mm, config.cameras.hfov_deg, config.control, config.detector};
  }

  // Queues `command`, and runs `also` under the same lock (the mode name and parameters change
  // only with a command that was accepted). Unavailable when the queue is full.
  CommandResult enqueue(std::function<void(LoopCycle&)> command,
                        const std::function<void()>& also = {}) {
    std::lock_guard lock(queue_mutex_);
    if (queue_.size() >= options_.max_queued_commands) return busy(queue_.size());
    queue_.push_back(std::move(command));
    if (also) also();
    return CommandResult::ok();
  }

  void drain() {
    std::vector<std::function<void(LoopCycle&)>> commands;
    {
      std::lock_guard lock(queue_mutex_);
      commands.swap(queue_);
    }
    for (auto& command : commands) command(cycle_);
  }

  bool step(double timeout_s) {
    std::lock_guard lock(step_mutex_);
    drain();
    auto frame = cycle_.waitFrame(timeout_s);
    drain();
    if (!frame) {
      cycle_.noFrame();
      rig_.servos().loopAlive();
      return false;
    }
    cycle_.process(*frame);
    rig_.servos().loopAlive();
    if (feed_.hasSubscribers()) {
      feed_.publish({cycle_.status(), std::min(frame->left.timestamp_s, frame->right.timestamp_s)});
    }
    {
      std::lock_guard lock(status_mutex_);
      ++cycles_;
    }
    status_changed_.notify_all();
    return true;
  }

  void run(std::stop_token stop) {
    restarting_ = false;
    while (!stop.stop_requested()) {
      // A source that is down returns after its timeout; the loop keeps going regardless.
      if (!step(options_.idle_timeout_s)) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }

  // The top of the loop thread caught `what`: stop the head the configured way, and start the
  // cycle again from neutral once the backoff is over.
  void failed(const std::string&) {
    restarting_ = true;
    rig_.servos().loopStopped();  // this silence is on purpose: no watchdog
    rig::runGuarded(failures_, [this] {
      rig::applyOnExit(rig_.servos(), servos_config_, rig_.clock());
    });
    std::lock_guard lock(step_mutex_);
    cycle_.restart();
  }

  std::string mode() const {
    std::lock_guard lock(queue_mutex_);
    return mode_;
  }

  LoopCycle cycle_;
  rig::Rig& rig_;
  ServosConfig servos_config_;
  LoopOptions options_;
  rig::FailureLog failures_{"control loop"};
  std::atomic<bool> restarting_{false};
  mutable std::mutex queue_mutex_;  // guards the queue, the mode name and the parameters
  std::vector<std::function<void(LoopCycle&)>> queue_;
  std::string mode_;
  RuntimeParameters parameters_;
  std::mutex step_mutex_;  // one cycle at a time, whoever runs it
  StatusFeed feed_;
  std::mutex status_mutex_;  // with status_changed_: readers waiting for the next cycle
  std::condition_variable status_changed_;
  std::uint64_t cycles_ = 0;
  std::atomic<bool> running_{false};
  std::jthread thread_;
};

ControlLoop::ControlLoop(const Config& config, rig::Rig& rig, FrameSink* sink,
                         LoopOptions options)
    : impl_(std::make_unique<Impl>(config, rig, sink, options)) {}

ControlLoop::~ControlLoop() { stop(); }

void ControlLoop::start() {
  if (impl_->thread_.joinable()) return;
  impl_->running_ = true;
  impl_->thread_ = std::jthread([impl = impl_.get()](std::stop_token stop) {
    rig::runRestarting(
        stop, impl->failures_, impl->options_.restart,
        [impl](std::stop_token s) { impl->run(s); },
        [impl](const std::string& what) { impl->failed(what); });
    impl->rig_.servos().loopStopped();
  });
}

void ControlLoop::stop() {
  if (!impl_->thread_.joinable()) return;
  impl_->thread_.request_stop();
  impl_->thread_.join();
  impl_->running_ = false;
  impl_->status_changed_.notify_all();
}

bool ControlLoop::running() const { return impl_->running_; }

std::uint64_t ControlLoop::cycles() const {
  std::lock_guard lock(impl_->status_mutex_);
  return impl_->cycles_;
}

bool ControlLoop::nextCycle(std::uint64_t after_cycle, double timeout_s) {
  if (!running()) {
    const double fps = std::max(1.0, impl_->cycle_.framesPerSecond());
    const int attempts = std::max(1, static_cast<int>(std::ceil(timeout_s * fps)));
    for (int i = 0; i < attempts; ++i) {
      if (step(1.0) && cycles() > after_cycle) return true;
    }
    return cycles() > after_cycle;
  }
  std::unique_lock lock(impl_->status_mutex_);
  return impl_->status_changed_.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] {
    return impl_->cycles_ > after_cycle || !running();
  }) && impl_->cycles_ > after_cycle;
}

std::optional<LoopStatus> ControlLoop::nextStatus(std::uint64_t after_frame, double timeout_s) {
  if (!running()) {
    // Nobody else runs the loop: run it here, a frame at a time, for up to timeout_s of frames.
    const double fps = std::max(1.0, impl_->cycle_.framesPerSecond());
    const int attempts = std::max(1, static_cast<int>(std::ceil(timeout_s * fps)));
    for (int i = 0; i < attempts; ++i) {
      step(1.0);
      LoopStatus s = status();
      if (s.frame > after_frame) return s;
    }
    return std::nullopt;
  }
  std::unique_lock lock(impl_->status_mutex_);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (true) {
    LoopStatus s = status();
    if (s.frame > after_frame) return s;
    if (!running()) return std::nullopt;
    if (impl_->status_changed_.wait_until(lock, deadline) == std::cv_status::timeout) {
      s = status();
      if (s.frame > after_frame) return s;
      return std::nullopt;
    }
  }
}

void ControlLoop::setCalibration(const geometry::HeadCalibration& calibration) {
  impl_->enqueue([calibration](LoopCycle& cycle) { cycle.setCalibration(calibration); });
}

bool ControlLoop::step(double timeout_s) { return impl_->step(timeout_s); }

LoopStatus ControlLoop::status() const {
  LoopStatus status = impl_->cycle_.status();
  status.mode = impl_->mode();  // a mode change shows at once, before the loop applies it
  // Live, not from the last cycle: a stuck loop publishes nothing, and the watchdog says so.
  status.servo_controller = impl_->rig_.servos().status();
  const rig::FailureRecord failures = impl_->failures_.snapshot();
  status.loop_failures = failures.count;
  status.last_loop_failure = failures.last;
  status.last_loop_failure_age_s = failures.last_age_s;
  status.restarting = impl_->restarting_;
  return status;
}

std::shared_ptr<StatusSubscription> ControlLoop::subscribe(std::size_t capacity) {
  return impl_->feed_.subscribe(capacity);
}

std::vector<DepthSample> ControlLoop::depthHistory() const { return impl_->cycle_.depthHistory(); }

std::vector<std::string> ControlLoop::modes() { return control::controllerModes(); }

CommandResult ControlLoop::setMode(const std::string& mode) {
  const auto modes = control::controllerModes();
  if (std::find(modes.begin(), modes.end(), mode) == modes.end()) {
    return badRequest("unknown mode '" + mode + "'", "valid modes: " + modeList());
  }
  return impl_->enqueue([mode](LoopCycle& cycle) { cycle.setMode(mode); },
                        [&] {
                          impl_->mode_ = mode;
                          impl_->parameters_.control.mode = mode;
                        });
}

CommandResult ControlLoop::jog(Joint joint, double delta_deg) {
  if (!std::isfinite(delta_deg)) return badRequest("bad delta_deg", "must be a finite number");
  const std::string mode = impl_->mode();
  if (mode != "manual") return conflict(mode, "jog");
  return impl_->enqueue([joint, delta_deg](LoopCycle& cycle) { cycle.jog(joint, delta_deg); });
}

CommandResult ControlLoop::recenter() {
  return impl_->enqueue([](LoopCycle& cycle) { cycle.recenter(); });
}

CommandResult ControlLoop::lookAt(const cv::Vec3d& point_mm) {
  if (!finite(point_mm)) return badRequest("bad point", "x, y and z must be finite numbers");
  if (point_mm[2] <= 0) return badRequest("bad point", "z must be in front of the head (> 0)");
  const std::string mode = impl_->mode();
  if (mode != "manual") return conflict(mode, "look at");
  return impl_->enqueue([point_mm](LoopCycle& cycle) { cycle.lookAt(point_mm); });
}

CommandResult ControlLoop::lookAtPixel(geometry::Eye eye, cv::Point2d pixel,
                                       std::optional<double> depth_mm) {
  if (!std::isfinite(pixel.x) || !std::isfinite(pixel.y)) {
    return badRequest("bad pixel", "x and y must be finite numbers");
  }
  if (!impl_->cycle_.insideImage(pixel)) return badRequest("bad pixel", "outside the image");
  if (depth_mm && !(std::isfinite(*depth_mm) && *depth_mm > 0)) {
    return badRequest("bad depth_mm", "must be a positive number of millimetres");
  }
  const std::string mode = impl_->mode();
  if (mode != "manual") return conflict(mode, "look at");
  return impl_->enqueue(
      [eye, pixel, depth_mm](LoopCycle& cycle) { cycle.lookAtPixel(eye, pixel, depth_mm); });
}

CommandResult ControlLoop::fixate() {
  const std::string mode = impl_->mode();
  if (mode != "geometric") {
    return {CommandResult::Code::Conflict, "fixate needs geometric mode",
            "the head is in " + mode + " mode"};
  }
  return impl_->enqueue([](LoopCycle& cycle) { cycle.requestFixation(); });
}

CommandResult ControlLoop::setRuntimeParameters(const RuntimeParameters& parameters) {
  if (CommandResult invalid = validateParameters(parameters); !invalid.isOk()) return invalid;
  try {
    vision::FaceDetector probe(parameters.detector);  // a cascade that does not load is refused
  } catch (const std::exception& e) {
    return badRequest("bad detector.cascade", e.what());
  }
  return impl_->enqueue(
      [parameters](LoopCycle& cycle) {
        cycle.setParameters(parameters.baseline_mm, parameters.hfov_deg, parameters.control,
                            parameters.detector);
      },
      [&] {
        impl_->parameters_ = parameters;
        impl_->mode_ = parameters.control.mode;
      });
}

RuntimeParameters ControlLoop::runtimeParameters() const {
  std::lock_guard lock(impl_->queue_mutex_);
  return impl_->parameters_;
}

}  // namespace vergence::loop

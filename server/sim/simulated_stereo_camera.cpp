// Pacing, latency and sensor effects around the scene renderer.
#include "vergence/sim/simulated_stereo_camera.hpp"

#include <chrono>
#include <opencv2/core/utility.hpp>

namespace vergence::sim {

SimulatedStereoCamera::SimulatedStereoCamera(const SimulatedCameraSettings& settings,
                                             std::shared_ptr<const SceneRenderer> renderer,
                                             WorldAt world, const rig::Clock& clock,
                                             rig::SimulatedClock* stepped_clock)
    : settings_(settings),
      renderer_(std::move(renderer)),
      sensor_({renderer_->camera(geometry::Eye::Left).width(),
               renderer_->camera(geometry::Eye::Left).height()},
              settings.blur_sigma, settings.noise_sigma, settings.seed),
      world_(std::move(world)),
      clock_(clock),
      stepped_clock_(stepped_clock) {
  status_.simulated = true;
  for (rig::CameraState* eye : {&status_.left, &status_.right}) {
    eye->source = "sim";
    eye->ok = true;
  }
  if (!stepped_clock_) thread_ = std::jthread([this](std::stop_token stop) { run(stop); });
}

SimulatedStereoCamera::~SimulatedStereoCamera() {
  thread_.request_stop();
  ready_.notify_all();
}

int SimulatedStereoCamera::width() const {
  return renderer_->camera(geometry::Eye::Left).width();
}
int SimulatedStereoCamera::height() const {
  return renderer_->camera(geometry::Eye::Left).height();
}

rig::StereoFrame SimulatedStereoCamera::renderAt(double time_s, std::uint64_t render_index) const {
  const WorldState world = world_(time_s);
  rig::StereoFrame frame;
  // The two eyes are independent: render them side by side on OpenCV's pool.
  cv::parallel_for_(cv::Range(0, 2), [&](const cv::Range& eyes) {
    for (int e = eyes.start; e < eyes.end; ++e) {
      cv::Mat image =
          renderer_->render(world.physical, static_cast<geometry::Eye>(e), world.target_mm);
      sensor_.apply(image, render_index, e);
      rig::Frame& out = e == 0 ? frame.left : frame.right;
      out.image = image;
      out.timestamp_s = time_s;
    }
  });
  return frame;
}

// Renders the frame exposed at `time_s` and returns the one due now, `latency_frames` older.
rig::StereoFrame SimulatedStereoCamera::produce(double time_s) {
  const double period = 1.0 / settings_.fps;
  if (renders_ == 0) {
    // As if the camera had been running before: the pipeline starts full, so the first frame
    // is already late and timestamps still only grow.
    for (int i = settings_.latency_frames; i > 0; --i) {
      in_flight_.push_back(renderAt(time_s - i * period, renders_++));
    }
  }
  in_flight_.push_back(renderAt(time_s, renders_++));
  rig::StereoFrame due = std::move(in_flight_.front());
  in_flight_.pop_front();
  ++delivered_;
  due.left.sequence = due.right.sequence = delivered_;
  return due;
}

void SimulatedStereoCamera::publish(rig::StereoFrame frame) {
  std::lock_guard lock(mutex_);
  if (latest_) {
    ++status_.left.dropped;
    ++status_.right.dropped;
  }
  latest_ = std::move(frame);
  ready_.notify_all();
}

void SimulatedStereoCamera::run(const std::stop_token& stop) {
  const double period = 1.0 / settings_.fps;
  double due = clock_.now();
  while (!stop.stop_requested()) {
    clock_.sleepUntil(due);
    if (stop.stop_requested()) break;
    publish(produce(due));
    due += period;
    // Behind by more than a frame (a slow machine): skip ahead rather than race to catch up.
    if (clock_.now() > due + period) due = clock_.now();
  }
}

std::optional<rig::StereoFrame> SimulatedStereoCamera::next(double timeout_s) {
  std::optional<rig::StereoFrame> frame;
  if (stepped_clock_) {
    stepped_clock_->advance(1.0 / settings_.fps);
    frame = produce(stepped_clock_->now());
  } else {
    std::unique_lock lock(mutex_);
    const auto timeout = std::chrono::duration<double>(timeout_s);
    if (!ready_.wait_for(lock, timeout, [&] { return latest_.has_value(); })) return std::nullopt;
    frame = std::move(latest_);
    latest_.reset();
  }
  std::lock_guard lock(mutex_);
  const double now = frame->left.timestamp_s;
  if (last_delivery_s_ >= 0 && now > last_delivery_s_) {
    const double rate = 1.0 / (now - last_delivery_s_);
    const double smoothed = status_.left.fps > 0 ? 0.9 * status_.left.fps + 0.1 * rate : rate;
    status_.left.fps = status_.right.fps = smoothed;
  }
  last_delivery_s_ = now;
  ++status_.left.frames;
  ++status_.right.frames;
  return frame;
}

rig::StereoCameraStatus SimulatedStereoCamera::status() const {
  std::lock_guard lock(mutex_);
  return status_;
}

}  // namespace vergence::sim

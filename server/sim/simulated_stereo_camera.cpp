// Pacing, latency, stamping and sensor effects around the scene renderer.
#include "vergence/sim/simulated_stereo_camera.hpp"

#include <chrono>
#include <cmath>
#include <limits>

#include <opencv2/core/utility.hpp>

namespace vergence::sim {

namespace {
constexpr double kDueSlackS = 1e-9;  // exposure + latency sums rounding either way of a step
}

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
      stepped_clock_(stepped_clock),
      latency_{rig::CameraLatency(settings.configured_latency_s[0]),
               rig::CameraLatency(settings.configured_latency_s[1])} {
  status_.simulated = true;
  for (rig::CameraState* eye : {&status_.left, &status_.right}) {
    eye->source = "sim";
    eye->ok = true;
    eye->timestamp_source = settings_.stamp_exposure ? rig::TimestampSource::Simulated
                                                     : rig::TimestampSource::Arrival;
    eye->timestamp_detail = settings_.stamp_exposure ? "exposure time, as a driver stamps it"
                                                     : "arrival only, no exposure time given";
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

void SimulatedStereoCamera::setLatencyS(int eye, std::optional<double> latency_s) {
  rig::checkEye(eye);
  latency_[eye].set(latency_s);
}

rig::StereoFrame SimulatedStereoCamera::renderAt(double time_s, std::uint64_t render_index) const {
  const WorldState world = world_(time_s);
  rig::StereoFrame frame;
  // The two eyes are independent: render them side by side on OpenCV's pool.
  cv::parallel_for_(cv::Range(0, 2), [&](const cv::Range& eyes) {
    for (int e = eyes.start; e < eyes.end; ++e) {
      cv::Mat image =
          renderer_->render(world.physical, static_cast<geometry::Eye>(e), world.target);
      sensor_.apply(image, render_index, e);
      rig::Frame& out = e == 0 ? frame.left : frame.right;
      out.image = image;
      out.timestamp_s = out.arrival_s = time_s;
      out.timestamp_source = rig::TimestampSource::Simulated;
    }
  });
  return frame;
}

// What the head can know of a frame: its exposure (or only its arrival) and the configured
// or measured latency; the true latency stays here.
void SimulatedStereoCamera::stamp(rig::Frame& frame, int eye, double exposure_s,
                                  double arrival_s) const {
  const rig::TimestampSource source = settings_.stamp_exposure ? rig::TimestampSource::Simulated
                                                               : rig::TimestampSource::Arrival;
  const rig::ExposureEstimate estimate =
      latency_[eye].exposure(source, settings_.stamp_exposure ? exposure_s : arrival_s);
  frame.timestamp_s = estimate.timestamp_s;
  frame.timing_uncertainty_s = estimate.uncertainty_s;
  frame.timestamp_source = source;
  frame.arrival_s = arrival_s;
}

void SimulatedStereoCamera::expose(double time_s) {
  const double period = 1.0 / settings_.fps;
  if (renders_ == 0) {
    // As if the camera had been running before: the pipeline starts full, so the first frame
    // is already late and timestamps still only grow.
    const int earlier = static_cast<int>(std::ceil(settings_.latency_s / period - 1e-9));
    for (int i = earlier; i > 0; --i) {
      const double t = time_s - i * period;
      in_flight_.push_back({renderAt(t, renders_++), t, t + settings_.latency_s});
    }
  }
  in_flight_.push_back({renderAt(time_s, renders_++), time_s, time_s + settings_.latency_s});
}

std::optional<rig::StereoFrame> SimulatedStereoCamera::deliverDue(double now_s) {
  std::optional<InFlight> due;
  int skipped = 0;
  while (!in_flight_.empty() && in_flight_.front().delivery_s <= now_s + kDueSlackS) {
    if (due) ++skipped;
    due = std::move(in_flight_.front());
    in_flight_.pop_front();
  }
  if (!due) return std::nullopt;
  if (skipped > 0) {
    std::lock_guard lock(mutex_);
    status_.left.dropped += skipped;
    status_.right.dropped += skipped;
  }
  // Stepped, the arrival is the step's time; in real time it is when it really happened.
  const double arrival = stepped_clock_ ? now_s : std::max(now_s, clock_.now());
  stamp(due->frame.left, 0, due->exposure_s, arrival);
  stamp(due->frame.right, 1, due->exposure_s, arrival);
  ++delivered_;
  due->frame.left.sequence = due->frame.right.sequence = delivered_;
  return std::move(due->frame);
}

void SimulatedStereoCamera::publish(rig::StereoFrame frame) {
  std::lock_guard lock(mutex_);
  for (rig::CameraState* eye : {&status_.left, &status_.right}) {
    eye->ok = true;
    eye->error.clear();
  }
  if (latest_) {
    ++status_.left.dropped;
    ++status_.right.dropped;
  }
  latest_ = std::move(frame);
  ready_.notify_all();
}

// A failure while rendering (a channel the Maestro lacks, out of memory) is caught, counted
// and shown on both eyes; the renderer starts again after a short backoff.
void SimulatedStereoCamera::run(std::stop_token stop) {
  rig::runRestarting(
      stop, failures_, rig::RestartPolicy{0.1, 2.0}, [this](std::stop_token s) { pace(s); },
      [this](const std::string& what) {
        std::lock_guard lock(mutex_);
        for (rig::CameraState* eye : {&status_.left, &status_.right}) {
          eye->ok = false;
          eye->error = "sim: rendering failed: " + what;
        }
      });
}

void SimulatedStereoCamera::pace(std::stop_token stop) {
  const double period = 1.0 / settings_.fps;
  double next_exposure = clock_.now();
  while (!stop.stop_requested()) {
    const double next_delivery =
        in_flight_.empty() ? std::numeric_limits<double>::infinity() : in_flight_.front().delivery_s;
    const double wake = std::min(next_exposure, next_delivery);
    clock_.sleepUntil(wake);
    if (stop.stop_requested()) break;
    if (next_exposure <= wake) {
      expose(next_exposure);
      next_exposure += period;
      // Behind by more than a frame (a slow machine): skip ahead rather than race to catch up.
      if (clock_.now() > next_exposure + period) next_exposure = clock_.now();
    }
    if (auto frame = deliverDue(clock_.now())) publish(std::move(*frame));
  }
}

std::optional<rig::StereoFrame> SimulatedStereoCamera::next(double timeout_s) {
  std::optional<rig::StereoFrame> frame;
  if (stepped_clock_) {
    // From event to event: each exposure on the frame clock, and each frame's arrival its true
    // latency after its exposure, between the exposures where the latency puts it (not at the
    // next one: a 50 ms camera at 30 fps would arrive 67 ms late, and always just as a frame is
    // exposed, which no real camera does).
    const double period = 1.0 / settings_.fps;
    if (next_exposure_s_ < 0) next_exposure_s_ = stepped_clock_->now() + period;
    while (in_flight_.empty() || in_flight_.front().delivery_s >= next_exposure_s_ - kDueSlackS) {
      stepped_clock_->set(std::max(stepped_clock_->now(), next_exposure_s_));
      expose(next_exposure_s_);
      next_exposure_s_ += period;
      if (!in_flight_.empty() && in_flight_.front().delivery_s <= stepped_clock_->now() + kDueSlackS) break;
    }
    stepped_clock_->set(std::max(stepped_clock_->now(), in_flight_.front().delivery_s));
    frame = deliverDue(stepped_clock_->now());
    if (!frame) return std::nullopt;  // cannot happen: one is due by now
  } else {
    std::unique_lock lock(mutex_);
    const auto timeout = std::chrono::duration<double>(timeout_s);
    if (!ready_.wait_for(lock, timeout, [&] { return latest_.has_value(); })) return std::nullopt;
    frame = std::move(latest_);
    latest_.reset();
  }
  std::lock_guard lock(mutex_);
  const double now = frame->left.arrival_s;
  if (last_delivery_s_ >= 0 && now > last_delivery_s_) {
    const double rate = 1.0 / (now - last_delivery_s_);
    const double smoothed = status_.left.fps > 0 ? 0.9 * status_.left.fps + 0.1 * rate : rate;
    status_.left.fps = status_.right.fps = smoothed;
  }
  last_delivery_s_ = now;
  ++status_.left.frames;
  ++status_.right.frames;
  status_.left.timing_uncertainty_s = frame->left.timing_uncertainty_s;
  status_.right.timing_uncertainty_s = frame->right.timing_uncertainty_s;
  return frame;
}

rig::StereoCameraStatus SimulatedStereoCamera::status() const {
  const rig::FailureRecord failures = failures_.snapshot();
  std::lock_guard lock(mutex_);
  rig::StereoCameraStatus status = status_;
  for (int eye = 0; eye < 2; ++eye) {
    rig::CameraState& state = eye == 0 ? status.left : status.right;
    state.latency_s = latency_[eye].latencyS();
    state.latency_origin = latency_[eye].origin();
    state.thread_failures = failures.count;
    state.last_failure = failures.last;
  }
  return status;
}

}  // namespace vergence::sim

// Playback of a recording as the camera pair (see replay_stereo_camera.hpp).
#include "vergence/rig/replay_stereo_camera.hpp"

#include <algorithm>
#include <chrono>
#include <thread>

namespace vergence::rig {

ReplayStereoCamera::ReplayStereoCamera(std::shared_ptr<const Recording> recording,
                                       std::string source, const Clock& clock,
                                       SimulatedClock* stepped_clock, ReplayOptions options)
    : recording_(std::move(recording)),
      source_(std::move(source)),
      clock_(clock),
      stepped_clock_(stepped_clock),
      options_(options) {}

double ReplayStereoCamera::dueTime(std::size_t index) const {
  const auto& frames = recording_->frames();
  return base_clock_s_ + frames[index].timeS() - frames.front().timeS();
}

void ReplayStereoCamera::wrap() {
  const auto& frames = recording_->frames();
  // The next pass starts one mean frame interval after this one's last frame.
  const double interval =
      frames.size() > 1 ? recording_->durationS() / double(frames.size() - 1) : 1.0 / 30.0;
  base_clock_s_ += recording_->durationS() + interval;
  next_ = 0;
  std::lock_guard lock(mutex_);
  ++passes_;
}

std::optional<StereoFrame> ReplayStereoCamera::next(double timeout_s) {
  const auto& frames = recording_->frames();
  if (!started_) {
    started_ = true;
    base_clock_s_ = clock_.now();
  }
  if (next_ >= frames.size()) {
    if (options_.loop) {
      wrap();
    } else {
      {
        std::lock_guard lock(mutex_);
        finished_ = true;
        error_ = "replay ended: all " + std::to_string(frames.size()) + " frames played";
      }
      // Nothing more will come; do not let a caller spin.
      std::this_thread::sleep_for(std::chrono::duration<double>(std::clamp(timeout_s, 0.0, 0.02)));
      return std::nullopt;
    }
  }
  if (!options_.realtime) return deliver(next_);

  const double now = clock_.now();
  const double due = dueTime(next_);
  if (due > now + timeout_s) {
    clock_.sleepUntil(now + timeout_s);
    return std::nullopt;
  }
  clock_.sleepUntil(due);
  // A late reader gets the newest frame that is due, as a live camera's reader would.
  std::size_t index = next_;
  const double after = clock_.now();
  while (index + 1 < frames.size() && dueTime(index + 1) <= after) ++index;
  if (index > next_) {
    std::lock_guard lock(mutex_);
    dropped_ += index - next_;
  }
  return deliver(index);
}

std::optional<StereoFrame> ReplayStereoCamera::deliver(std::size_t index) {
  const RecordedFrame& recorded = recording_->frames()[index];
  next_ = index + 1;
  StereoFrame pair;
  for (int eye = 0; eye < 2; ++eye) {
    Frame& frame = eye == 0 ? pair.left : pair.right;
    try {
      frame.encoded = recording_->readJpeg(eye, index);
      frame.image = decoder_->decode(frame.encoded->data(), frame.encoded->size());
    } catch (const std::exception& e) {
      decoder_ = std::make_unique<JpegDecoder>();
      std::lock_guard lock(mutex_);
      error_ = recording_->describe(eye, index) + ": " + e.what();
      if (first_error_.empty()) first_error_ = error_;
      return std::nullopt;
    }
    if (frame.image.cols != width() || frame.image.rows != height()) {
      std::lock_guard lock(mutex_);
      error_ = recording_->describe(eye, index) + ": " + std::to_string(frame.image.cols) + "x" +
               std::to_string(frame.image.rows) + " pixels, but session.json says " +
               std::to_string(width()) + "x" + std::to_string(height());
      if (first_error_.empty()) first_error_ = error_;
      return std::nullopt;
    }
    frame.timestamp_s =
        base_clock_s_ + recorded.eyes[eye].t_s - recording_->frames().front().timeS();
    frame.sequence = sequence_ + 1;
    // As the recording rig knew it: the replayed loop then trusts each frame's time as the
    // recorded one did (frames taken while moving are measured only from exact stamps).
    if (recorded.eyes[eye].timestamp_source) {
      frame.timestamp_source = *recorded.eyes[eye].timestamp_source;
      frame.timing_uncertainty_s = recorded.eyes[eye].timing_uncertainty_s;
    }
  }
  ++sequence_;
  const double time_s = pair.left.timestamp_s;
  if (stepped_clock_)
    stepped_clock_->set(std::max(stepped_clock_->now(), std::max(time_s, pair.right.timestamp_s)));
  std::lock_guard lock(mutex_);
  last_ = index;
  error_.clear();
  ++frames_;
  if (last_time_s_ >= 0 && time_s > last_time_s_) {
    const double hz = 1.0 / (time_s - last_time_s_);
    fps_ = fps_ > 0 ? 0.9 * fps_ + 0.1 * hz : hz;
  }
  last_time_s_ = time_s;
  return pair;
}

StereoCameraStatus ReplayStereoCamera::status() const {
  std::lock_guard lock(mutex_);
  CameraState state;
  state.source = source_;
  state.ok = error_.empty();
  state.error = error_;
  state.fps = fps_;
  state.frames = frames_;
  state.dropped = dropped_;
  StereoCameraStatus status;
  status.left = state;
  status.right = state;
  return status;
}

std::optional<std::size_t> ReplayStereoCamera::lastIndex() const {
  std::lock_guard lock(mutex_);
  return last_;
}

bool ReplayStereoCamera::finished() const {
  std::lock_guard lock(mutex_);
  return finished_;
}

std::string ReplayStereoCamera::firstError() const {
  std::lock_guard lock(mutex_);
  return first_error_;
}

}  // namespace vergence::rig

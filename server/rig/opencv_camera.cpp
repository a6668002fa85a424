// A real camera read on its own thread through OpenCV, newest frame wins.
#include "vergence/rig/opencv_camera.hpp"

#include <algorithm>
#include <filesystem>

#include <opencv2/imgproc.hpp>

namespace vergence::rig {

namespace {
// OpenCV's reader hides whatever stamp the source had (a driver's, an X-Timestamp).
constexpr const char* kArrivalDetail = "arrival: OpenCV gives no exposure stamp";
}  // namespace

OpenCvCamera::OpenCvCamera(CameraRequest request, const Clock& clock, BackoffPolicy backoff)
    : request_(std::move(request)),
      kind_(classifySource(request_.source)),
      clock_(clock),
      backoff_(backoff),
      latency_(request_.latency_s),
      failures_("camera reader (" + request_.source + ")") {
  state_.source = request_.source;
  state_.error = "not opened yet";
  state_.timestamp_source = TimestampSource::Arrival;
  state_.timestamp_detail = kArrivalDetail;
  thread_ = std::jthread([this](std::stop_token stop) { run(stop); });
}

OpenCvCamera::~OpenCvCamera() {
  thread_.request_stop();
  arrived_.notify_all();
}

bool OpenCvCamera::open() {
  capture_.release();
  bool opened = false;
  switch (kind_) {
    case SourceKind::DeviceIndex:
      opened = capture_.open(std::stoi(request_.source), cv::CAP_V4L2);
      break;
    case SourceKind::DevicePath:
      opened = capture_.open(request_.source, cv::CAP_V4L2);
      break;
    case SourceKind::Url:
    case SourceKind::File:
      if (kind_ == SourceKind::File && !std::filesystem::exists(request_.source)) {
        failed("no such file");
        return false;
      }
      opened = capture_.open(request_.source, cv::CAP_FFMPEG);
      break;
  }
  if (!opened) {
    failed(kind_ == SourceKind::Url ? "cannot connect or not a video stream"
                                    : "cannot be opened as a camera (missing, busy, or not in the video group)");
    return false;
  }
  if (kind_ == SourceKind::DeviceIndex || kind_ == SourceKind::DevicePath) {
    // Many webcams deliver 30 fps at 640x480 only as MJPG; ask for it, take what is granted.
    capture_.set(cv::CAP_PROP_FOURCC, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'));
    capture_.set(cv::CAP_PROP_FRAME_WIDTH, request_.width);
    capture_.set(cv::CAP_PROP_FRAME_HEIGHT, request_.height);
    capture_.set(cv::CAP_PROP_FPS, request_.fps);
    capture_.set(cv::CAP_PROP_BUFFERSIZE, 1);
  }
  return true;
}

void OpenCvCamera::failed(const std::string& why) {
  std::lock_guard lock(mutex_);
  state_.ok = false;
  state_.error = request_.source + ": " + why;
}

void OpenCvCamera::publish(cv::Mat image, double arrival_s) {
  // The camera model is built for the configured size; a camera that grants another one is
  // scaled to it, so pixels and the model always agree.
  if (image.cols != request_.width || image.rows != request_.height) {
    cv::resize(image, image, cv::Size(request_.width, request_.height), 0, 0, cv::INTER_AREA);
  }
  if (image.channels() == 1) cv::cvtColor(image, image, cv::COLOR_GRAY2BGR);
  std::lock_guard lock(mutex_);
  const std::uint64_t sequence = newest_ ? newest_->sequence + 1 : 1;
  if (newest_ && newest_->sequence > taken_) ++state_.dropped;
  // OpenCV hides any stamp the source had: arrival minus the latency is all there is.
  const ExposureEstimate exposure = latency_.exposure(TimestampSource::Arrival, arrival_s);
  Frame frame;
  frame.image = std::move(image);
  frame.timestamp_s = exposure.timestamp_s;
  frame.sequence = sequence;
  frame.arrival_s = arrival_s;
  frame.timestamp_source = TimestampSource::Arrival;
  frame.timing_uncertainty_s = exposure.uncertainty_s;
  newest_ = std::move(frame);
  state_.timing_uncertainty_s = exposure.uncertainty_s;
  arrivals_.arrived(state_, arrival_s);
  arrived_.notify_all();
}

// An exception from OpenCV or the backend (cv::Exception on a broken stream, bad_alloc) must
// not end the reader: it is logged and counted, the source is closed and reported down, and
// the reader starts again after a backoff.
void OpenCvCamera::run(std::stop_token stop) {
  runRestarting(
      stop, failures_, RestartPolicy{backoff_.initial_s, backoff_.max_s},
      [this](std::stop_token s) { read(s); },
      [this](const std::string& what) {
        capture_.release();
        failed("reader failed: " + what);
      });
  capture_.release();
}

void OpenCvCamera::read(std::stop_token stop) {
  double backoff = backoff_.initial_s;
  double next_frame_due = clock_.now();
  while (!stop.stop_requested()) {
    if (!capture_.isOpened()) {
      if (!open()) {
        {
          std::lock_guard lock(mutex_);
          ++state_.reopen_attempts;
        }
        std::unique_lock lock(mutex_);
        arrived_.wait_for(lock, stop, std::chrono::duration<double>(backoff), [] { return false; });
        backoff = std::min(backoff * 2, backoff_.max_s);
        continue;
      }
      backoff = backoff_.initial_s;
    }
    cv::Mat image;
    if (!capture_.read(image) || image.empty()) {
      if (kind_ == SourceKind::File && capture_.get(cv::CAP_PROP_FRAME_COUNT) > 0 &&
          capture_.set(cv::CAP_PROP_POS_FRAMES, 0) && capture_.read(image) && !image.empty()) {
        // A file loops: demos and tests run for as long as they like.
      } else {
        capture_.release();
        failed(kind_ == SourceKind::File ? "cannot be read" : "stopped delivering frames (unplugged?)");
        continue;
      }
    }
    if (kind_ == SourceKind::File) {
      // A file would otherwise be read as fast as the disk allows; play it at the camera rate.
      next_frame_due += 1.0 / request_.fps;
      clock_.sleepUntil(next_frame_due);
      if (clock_.now() - next_frame_due > 1.0) next_frame_due = clock_.now();
    }
    publish(std::move(image), clock_.now());
  }
}

std::optional<Frame> OpenCvCamera::newerThan(std::uint64_t after, double timeout_s) {
  std::unique_lock lock(mutex_);
  const bool got = arrived_.wait_for(lock, std::chrono::duration<double>(timeout_s),
                                     [&] { return newest_ && newest_->sequence > after; });
  if (!got) return std::nullopt;
  taken_ = newest_->sequence;
  return newest_;
}

CameraState OpenCvCamera::state() const {
  const FailureRecord failures = failures_.snapshot();
  std::lock_guard lock(mutex_);
  CameraState state = state_;
  state.latency_s = latency_.latencyS();
  state.latency_origin = latency_.origin();
  state.thread_failures = failures.count;
  state.last_failure = failures.last;
  return state;
}

}  // namespace vergence::rig

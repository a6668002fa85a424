// A V4L2 capture device read through mmap buffers on its own thread, the driver's stamps kept.
#include "vergence/rig/v4l2_camera.hpp"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <system_error>

#include "vergence/log/log.hpp"

namespace vergence::rig {

namespace {
// Four buffers, as ustreamer and mjpg-streamer ask: one being filled, one being decoded, and
// slack for a decode that takes longer than a frame now and then.
constexpr std::uint32_t kBufferCount = 4;
// poll() returns at least this often, so a stop is seen within it even from a silent camera.
constexpr int kPollTimeoutMs = 100;
constexpr const char* kMonotonicDetail = "driver: V4L2 buffer stamp on CLOCK_MONOTONIC";
constexpr const char* kNotMonotonicDetail =
    "arrival: the driver's stamps are not on CLOCK_MONOTONIC";

// Every ioctl again when a signal interrupts it (EINTR): a signal is not the device failing.
int xioctl(int fd, unsigned long request, void* arg) {
  int result = 0;
  do {
    result = ::ioctl(fd, request, arg);
  } while (result == -1 && errno == EINTR);
  return result;
}

std::string errorText(int error) {
  return std::system_category().message(error);
}

// What an unplugged camera answers: uvcvideo says ENODEV once the device is gone, EIO for a
// transfer that failed on the way out.
bool deviceVanished(int error) {
  return error == ENODEV || error == EIO || error == ENXIO;
}

std::string ioctlFailure(const char* request, int error) {
  if (deviceVanished(error)) return "the device went away (" + errorText(error) + "; unplugged?)";
  return std::string(request) + ": " + errorText(error);
}

std::string openErrorText(int error) {
  switch (error) {
    case ENOENT:
      return "no such device (not plugged in, or another index?)";
    case EACCES:
    case EPERM:
      return "permission denied (is the user in the video group?)";
    case EBUSY:
      return "busy (another program is reading it)";
    default:
      return "cannot be opened: " + errorText(error);
  }
}

std::string cString(const std::uint8_t* text, std::size_t size) {
  const auto* begin = reinterpret_cast<const char*>(text);
  return std::string(begin, strnlen(begin, size));
}
}  // namespace

std::string v4l2DevicePath(const std::string& source) {
  return classifySource(source) == SourceKind::DeviceIndex ? "/dev/video" + source : source;
}

// The open node, its mapped buffers and whether it streams; all of it undone when it goes, so
// a reopen or a stop never leaks a mapping or a descriptor.
class V4l2Device {
 public:
  struct Buffer {
    void* start = MAP_FAILED;
    std::size_t length = 0;
  };

  explicit V4l2Device(int fd) : fd_(fd) {}
  ~V4l2Device() {
    if (streaming_) {
      v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      xioctl(fd_, VIDIOC_STREAMOFF, &type);
    }
    for (const Buffer& buffer : buffers_) ::munmap(buffer.start, buffer.length);
    ::close(fd_);
  }
  V4l2Device(const V4l2Device&) = delete;
  V4l2Device& operator=(const V4l2Device&) = delete;

  int fd() const { return fd_; }
  const std::vector<Buffer>& buffers() const { return buffers_; }

  // REQBUFS, QUERYBUF and mmap each, QBUF them all, STREAMON; why not, or nullopt.
  std::optional<std::string> startStreaming() {
    v4l2_requestbuffers request{};
    request.count = kBufferCount;
    request.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    request.memory = V4L2_MEMORY_MMAP;
    if (xioctl(fd_, VIDIOC_REQBUFS, &request) != 0)
      return "VIDIOC_REQBUFS (mmap buffers): " + errorText(errno);
    if (request.count < 2) {
      return "the driver granted " + std::to_string(request.count) +
             " buffer(s), two at least are needed";
    }
    for (std::uint32_t index = 0; index < request.count; ++index) {
      v4l2_buffer buffer = bufferAt(index);
      if (xioctl(fd_, VIDIOC_QUERYBUF, &buffer) != 0) return "VIDIOC_QUERYBUF: " + errorText(errno);
      void* start =
          ::mmap(nullptr, buffer.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd_, buffer.m.offset);
      if (start == MAP_FAILED)
        return "mmap of buffer " + std::to_string(index) + ": " + errorText(errno);
      buffers_.push_back({start, buffer.length});
    }
    for (std::uint32_t index = 0; index < request.count; ++index) {
      v4l2_buffer buffer = bufferAt(index);
      if (xioctl(fd_, VIDIOC_QBUF, &buffer) != 0) return "VIDIOC_QBUF: " + errorText(errno);
    }
    v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (xioctl(fd_, VIDIOC_STREAMON, &type) != 0) return "VIDIOC_STREAMON: " + errorText(errno);
    streaming_ = true;
    return std::nullopt;
  }

  static v4l2_buffer bufferAt(std::uint32_t index) {
    v4l2_buffer buffer{};
    buffer.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    buffer.memory = V4L2_MEMORY_MMAP;
    buffer.index = index;
    return buffer;
  }

  GrantedFormat format;
  std::optional<std::uint32_t> last_sequence;  // the driver's frame counter, to see its drops

 private:
  int fd_;
  std::vector<Buffer> buffers_;
  bool streaming_ = false;
};

namespace {
// A character device that answers VIDIOC_QUERYCAP as a video capture node with streaming I/O;
// the refusal, naming what it is instead, or nullopt. `card` is the driver's name for it.
std::optional<std::string> checkCaptureNode(int fd, std::string& card) {
  const auto refusal = [](const std::string& why) {
    return "not a V4L2 capture device (" + why + ")";
  };
  struct stat node {};
  if (::fstat(fd, &node) != 0) return refusal("fstat: " + errorText(errno));
  if (!S_ISCHR(node.st_mode)) return refusal("not a character device");
  v4l2_capability capability{};
  if (xioctl(fd, VIDIOC_QUERYCAP, &capability) != 0)
    return refusal("VIDIOC_QUERYCAP: " + errorText(errno));
  card = cString(capability.card, sizeof capability.card);
  if (const auto problem =
          captureCapabilityProblem(capability.capabilities, capability.device_caps)) {
    return refusal(*problem + ", card \"" + card + "\"");
  }
  return std::nullopt;
}

// VIDIOC_S_FMT for `width`x`height` in the best format the node lists (pixelFormatsToTry),
// the next one when the driver refuses or answers with one we cannot decode. `granted` is the
// driver's answer; the reason none would do, or nullopt.
std::optional<std::string> setFormat(int fd, int width, int height, GrantedFormat& granted) {
  std::vector<std::uint32_t> offered;
  v4l2_fmtdesc description{};
  description.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  for (description.index = 0; xioctl(fd, VIDIOC_ENUM_FMT, &description) == 0; ++description.index) {
    offered.push_back(description.pixelformat);
  }
  const std::vector<std::uint32_t> candidates = pixelFormatsToTry(offered);
  if (candidates.empty()) {
    std::string listed;
    for (std::uint32_t code : offered) listed += (listed.empty() ? "" : ", ") + fourccName(code);
    return "offers neither MJPEG nor YUYV (it lists " + listed + ")";
  }
  std::string why_not;
  for (std::uint32_t code : candidates) {
    v4l2_format format{};
    format.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    format.fmt.pix.width = static_cast<std::uint32_t>(width);
    format.fmt.pix.height = static_cast<std::uint32_t>(height);
    format.fmt.pix.pixelformat = code;
    format.fmt.pix.field = V4L2_FIELD_ANY;
    if (xioctl(fd, VIDIOC_S_FMT, &format) != 0) {
      why_not = "VIDIOC_S_FMT " + fourccName(code) + ": " +
                (errno == EBUSY ? "busy (another program is streaming from it)" : errorText(errno));
      continue;
    }
    // The driver answers with what it gives, which may be another size or format than asked.
    const v4l2_pix_format& pix = format.fmt.pix;
    const GrantedFormat answer{pix.pixelformat, static_cast<int>(pix.width),
                               static_cast<int>(pix.height), static_cast<int>(pix.bytesperline),
                               pix.sizeimage};
    if (const auto problem = grantedFormatProblem(answer)) {
      why_not = "asked for " + fourccName(code) + ": " + *problem;
      continue;
    }
    granted = answer;
    return std::nullopt;
  }
  return why_not;
}

// VIDIOC_S_PARM for `fps` where the driver lets the rate be set; what it grants is reported
// ("30 fps"), not insisted on.
std::string setFrameRate(int fd, double fps) {
  v4l2_streamparm parameters{};
  parameters.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (xioctl(fd, VIDIOC_G_PARM, &parameters) != 0 ||
      (parameters.parm.capture.capability & V4L2_CAP_TIMEPERFRAME) == 0) {
    return "the driver's own rate";
  }
  v4l2_fract& per_frame = parameters.parm.capture.timeperframe;
  if (const auto interval = frameIntervalFor(fps)) {
    per_frame.numerator = interval->numerator;
    per_frame.denominator = interval->denominator;
    // On success the answer is what was granted; on failure G_PARM's rate still stands.
    if (xioctl(fd, VIDIOC_S_PARM, &parameters) != 0) xioctl(fd, VIDIOC_G_PARM, &parameters);
  }
  const auto granted = framesPerSecond({per_frame.numerator, per_frame.denominator});
  if (!granted) return "the driver's own rate";
  char text[32];
  std::snprintf(text, sizeof text, "%g fps", *granted);
  return text;
}
}  // namespace

V4L2Camera::V4L2Camera(CameraRequest request, const Clock& clock, BackoffPolicy backoff)
    : request_(std::move(request)),
      path_(v4l2DevicePath(request_.source)),
      clock_(clock),
      backoff_(backoff),
      latency_(request_.latency_s),
      next_backoff_s_(backoff.initial_s),
      failures_("camera reader (" + request_.source + ")") {
  state_.source = request_.source;
  state_.error = "not opened yet";
  state_.timestamp_source = TimestampSource::Arrival;
  state_.timestamp_detail = "none yet: no frame from " + path_;
  thread_ = std::jthread([this](std::stop_token stop) { run(stop); });
}

V4L2Camera::~V4L2Camera() {
  thread_.request_stop();
  arrived_.notify_all();
}

void V4L2Camera::failed(const std::string& why) {
  std::lock_guard lock(mutex_);
  state_.ok = false;
  // The path as opened, so "0" says which node it was.
  state_.error = path_ + ": " + why;
}

void V4L2Camera::skipped(const std::string& why) {
  std::lock_guard lock(mutex_);
  ++state_.dropped;
  // One bad frame is skipped; a camera that sends nothing else never becomes ok, and says why.
  if (!state_.ok) state_.error = path_ + ": a frame is not usable: " + why;
}

void V4L2Camera::countDropped(std::uint64_t frames) {
  std::lock_guard lock(mutex_);
  state_.dropped += frames;
}

bool V4L2Camera::open() {
  device_.reset();
  const int fd = ::open(path_.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    failed(openErrorText(errno));
    return false;
  }
  auto device = std::make_unique<V4l2Device>(fd);  // closes it on every way out
  std::string card;
  std::optional<std::string> problem = checkCaptureNode(fd, card);
  if (!problem) problem = setFormat(fd, request_.width, request_.height, device->format);
  const std::string rate = problem ? "" : setFrameRate(fd, request_.fps);
  if (!problem) problem = device->startStreaming();
  if (problem) {
    failed(*problem);
    return false;
  }

  const GrantedFormat& granted = device->format;
  std::string granted_text = describeFormat(granted) + " at " + rate + ", \"" + card + "\"";
  if (granted.width != request_.width || granted.height != request_.height) {
    // Frames are scaled to the configured size, which the camera model is built for.
    granted_text += ", asked for " + std::to_string(request_.width) + "x" +
                    std::to_string(request_.height) + ": scaled to it";
  }
  log::info("camera " + request_.source, path_ + ": streaming " + granted_text);
  device_ = std::move(device);
  last_frame_at_ = clock_.now();
  std::lock_guard lock(mutex_);
  format_detail_ = granted_text;
  state_.error = path_ + ": streaming " + granted_text + ", no frame yet";
  return true;
}

bool V4L2Camera::readNewest() {
  pollfd waiting{device_->fd(), POLLIN, 0};
  const int ready = ::poll(&waiting, 1, kPollTimeoutMs);
  if (ready < 0) {
    if (errno == EINTR) return true;
    failed("poll: " + errorText(errno));
    return false;
  }
  if (ready == 0) {
    const double silence_limit = std::max(kMinSilenceS, 3.0 / std::max(request_.fps, 1e-3));
    if (clock_.now() - last_frame_at_ <= silence_limit) return true;
    failed("no frame for " + std::to_string(static_cast<int>(std::ceil(silence_limit))) +
           " s (stalled or unplugged?)");
    return false;
  }
  std::optional<v4l2_buffer> newest;
  if (!dequeueNewest(newest)) return false;
  if (newest) return decodeAndRequeue(*newest);
  if ((waiting.revents & (POLLERR | POLLHUP | POLLNVAL)) != 0) {
    failed("poll reports an error on the device (unplugged?)");
    return false;
  }
  return true;  // woken, but nothing filled after all
}

// Every buffer filled since the last poll; only the newest is kept, the others go back to the
// driver unread (counted as dropped), so a slow decode never makes the loop see old frames.
bool V4L2Camera::dequeueNewest(std::optional<v4l2_buffer>& newest) {
  V4l2Device& device = *device_;
  for (;;) {
    v4l2_buffer buffer = V4l2Device::bufferAt(0);
    if (xioctl(device.fd(), VIDIOC_DQBUF, &buffer) != 0) {
      const int error = errno;
      if (error == EAGAIN) return true;
      failed(ioctlFailure("VIDIOC_DQBUF", error));
      return false;
    }
    if (buffer.index >= device.buffers().size()) {
      failed("the driver returned buffer " + std::to_string(buffer.index) + " of " +
             std::to_string(device.buffers().size()));
      return false;
    }
    // The driver's own frame counter says how many it dropped for want of a queued buffer.
    if (device.last_sequence && buffer.sequence > std::uint64_t{*device.last_sequence} + 1) {
      countDropped(buffer.sequence - *device.last_sequence - 1);
    }
    device.last_sequence = buffer.sequence;
    if (newest) {
      countDropped(1);
      if (!requeue(*newest)) return false;
    }
    newest = buffer;
  }
}

bool V4L2Camera::requeue(v4l2_buffer& buffer) {
  if (xioctl(device_->fd(), VIDIOC_QBUF, &buffer) == 0) return true;
  failed(ioctlFailure("VIDIOC_QBUF", errno));
  return false;
}

// Decoded straight from the mapped buffer, which goes back to the driver before the frame is
// published; a frame that cannot be decoded is counted and skipped.
bool V4L2Camera::decodeAndRequeue(v4l2_buffer& filled) {
  const V4l2Device& device = *device_;
  const double arrival = clock_.now();
  last_frame_at_ = arrival;
  const BufferStamp stamp =
      bufferStamp(filled.flags, filled.timestamp, arrival, monotonicClockOffsetS(clock_));
  const V4l2Device::Buffer& memory = device.buffers()[filled.index];
  const auto* bytes = static_cast<const std::uint8_t*>(memory.start);
  const std::size_t used = std::min<std::size_t>(filled.bytesused, memory.length);
  cv::Mat image;
  std::shared_ptr<const std::vector<std::uint8_t>> jpeg;
  std::string unusable;
  if ((filled.flags & V4L2_BUF_FLAG_ERROR) != 0) {
    unusable = "the driver marked it corrupt";
  } else {
    try {
      image = decoder_.decode(device.format, bytes, used);
      // A JPEG of the configured size is passed on as it came (streams, recordings); one that
      // is scaled is not that image any more, one without its Huffman tables no browser shows.
      if (isJpegFormat(device.format.pixel_format) && image.cols == request_.width &&
          image.rows == request_.height && jpegHasHuffmanTables(bytes, used)) {
        jpeg = std::make_shared<const std::vector<std::uint8_t>>(bytes, bytes + used);
      }
    } catch (const FrameDecodeError& e) {
      unusable = e.what();
    }
  }
  if (!requeue(filled)) return false;
  if (!unusable.empty()) {
    skipped(unusable);
    return true;
  }
  next_backoff_s_ = backoff_.initial_s;
  publish(std::move(image), arrival, stamp, std::move(jpeg));
  return true;
}

void V4L2Camera::publish(cv::Mat image, double arrival_s, BufferStamp stamp,
                         std::shared_ptr<const std::vector<std::uint8_t>> jpeg) {
  // The camera model is built for the configured size; a camera that grants another one is
  // scaled to it, so pixels and the model always agree.
  if (image.cols != request_.width || image.rows != request_.height) {
    cv::resize(image, image, cv::Size(request_.width, request_.height), 0, 0, cv::INTER_AREA);
  }
  // As the MJPEG reader does for its part headers: the driver's stamp, the latency beyond it.
  const ExposureEstimate exposure = latency_.exposure(stamp.source, stamp.rig_s);
  Frame frame;
  frame.image = std::move(image);
  frame.timestamp_s = exposure.timestamp_s;
  frame.arrival_s = arrival_s;
  frame.timestamp_source = stamp.source;
  frame.timing_uncertainty_s = exposure.uncertainty_s;
  frame.encoded = std::move(jpeg);

  std::lock_guard lock(mutex_);
  frame.sequence = newest_ ? newest_->sequence + 1 : 1;
  if (newest_ && newest_->sequence > taken_) ++state_.dropped;
  state_.timestamp_source = stamp.source;
  state_.timestamp_detail =
      std::string(stamp.source == TimestampSource::Driver ? kMonotonicDetail
                                                          : kNotMonotonicDetail) +
      " (" + format_detail_ + ")";
  state_.timing_uncertainty_s = frame.timing_uncertainty_s;
  newest_ = std::move(frame);
  arrivals_.arrived(state_, arrival_s);
  arrived_.notify_all();
}

// An exception from the decoder or OpenCV (bad_alloc, a cv::Exception) must not end the
// reader: it is logged and counted, the device closed and reported down, and the reader starts
// again after a backoff.
void V4L2Camera::run(std::stop_token stop) {
  runRestarting(
      stop, failures_, RestartPolicy{backoff_.initial_s, backoff_.max_s},
      [this](std::stop_token s) { capture(s); },
      [this](const std::string& what) {
        device_.reset();
        failed("reader failed: " + what);
      });
  device_.reset();
}

void V4L2Camera::waitBeforeReopening(const std::stop_token& stop) {
  std::unique_lock lock(mutex_);
  ++state_.reopen_attempts;
  arrived_.wait_for(lock, stop, std::chrono::duration<double>(next_backoff_s_),
                    [] { return false; });
  next_backoff_s_ = std::min(next_backoff_s_ * 2, backoff_.max_s);
}

void V4L2Camera::capture(std::stop_token stop) {
  while (!stop.stop_requested()) {
    if (!device_ && !open()) {
      waitBeforeReopening(stop);
      continue;
    }
    if (readNewest()) continue;
    // Gone, stalled or failing: closed (buffers unmapped) before it is opened again.
    device_.reset();
    log::warn("camera " + request_.source, state().error + "; reopening");
    waitBeforeReopening(stop);
  }
}

std::optional<Frame> V4L2Camera::newerThan(std::uint64_t after, double timeout_s) {
  std::unique_lock lock(mutex_);
  const bool got = arrived_.wait_for(lock, std::chrono::duration<double>(timeout_s),
                                     [&] { return newest_ && newest_->sequence > after; });
  if (!got) return std::nullopt;
  taken_ = newest_->sequence;
  return newest_;
}

CameraState V4L2Camera::state() const {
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

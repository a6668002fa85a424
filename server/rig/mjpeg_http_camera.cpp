// MJPEG over HTTP read part by part: headers kept, stamps mapped, JPEG decoded and kept.
#include "vergence/rig/mjpeg_http_camera.hpp"

#include <httplib.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string_view>

#include "vergence/rig/jpeg_tables.hpp"

namespace vergence::rig {

namespace {
constexpr time_t kConnectTimeoutS = 3;
constexpr const char* kNoStampDetail = "arrival: the parts carry no X-Timestamp";
}  // namespace

std::optional<HttpUrl> parseHttpUrl(const std::string& url) {
  constexpr std::string_view kScheme = "http://";
  if (url.size() <= kScheme.size()) return std::nullopt;
  for (std::size_t i = 0; i < kScheme.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(url[i])) != kScheme[i]) return std::nullopt;
  }
  HttpUrl out;
  const std::string rest = url.substr(kScheme.size());
  const std::size_t slash = rest.find_first_of("/?");
  std::string authority = rest.substr(0, slash);
  if (slash != std::string::npos)
    out.path = rest[slash] == '/' ? rest.substr(slash) : "/" + rest.substr(slash);
  if (const std::size_t at = authority.rfind('@'); at != std::string::npos) {
    const std::string credentials = authority.substr(0, at);
    authority = authority.substr(at + 1);
    const std::size_t colon = credentials.find(':');
    out.user = credentials.substr(0, colon);
    out.password = colon == std::string::npos ? "" : credentials.substr(colon + 1);
  }
  // A bracketed IPv6 literal keeps its colons; the port follows the bracket.
  std::size_t port_colon = std::string::npos;
  if (!authority.empty() && authority.front() == '[') {
    const std::size_t close = authority.find(']');
    if (close == std::string::npos) return std::nullopt;
    out.host = authority.substr(1, close - 1);
    if (close + 1 < authority.size()) {
      if (authority[close + 1] != ':') return std::nullopt;
      port_colon = close + 1;
    }
  } else {
    port_colon = authority.find(':');
    out.host = authority.substr(0, port_colon);
  }
  if (out.host.empty()) return std::nullopt;
  if (port_colon != std::string::npos) {
    const std::string port = authority.substr(port_colon + 1);
    if (port.empty() || port.size() > 5 ||
        !std::all_of(port.begin(), port.end(), [](unsigned char c) { return std::isdigit(c); })) {
      return std::nullopt;
    }
    out.port = std::stoi(port);
    if (out.port < 1 || out.port > 65535) return std::nullopt;
  }
  return out;
}

std::optional<double> parsePartTimestamp(const std::string& value) {
  if (value.empty()) return std::nullopt;
  char* end = nullptr;
  const double stamp = std::strtod(value.c_str(), &end);
  if (end != value.c_str() + value.size() || !std::isfinite(stamp)) return std::nullopt;
  return stamp;
}

MjpegHttpCamera::MjpegHttpCamera(CameraRequest request, const Clock& clock, BackoffPolicy backoff)
    : request_(std::move(request)),
      clock_(clock),
      backoff_(backoff),
      latency_(request_.latency_s),
      failures_("camera reader (" + request_.source + ")") {
  const auto url = parseHttpUrl(request_.source);
  if (!url) throw std::invalid_argument(request_.source + ": not an http:// URL");
  url_ = *url;
  state_.source = request_.source;
  state_.error = "not connected yet";
  state_.timestamp_source = TimestampSource::Arrival;
  state_.timestamp_detail = kNoStampDetail;
  thread_ = std::jthread([this](std::stop_token stop) { run(stop); });
}

MjpegHttpCamera::~MjpegHttpCamera() {
  thread_.request_stop();
  {
    // A connection blocked in a read ends now rather than at its read timeout.
    std::lock_guard lock(client_mutex_);
    if (client_ != nullptr) client_->stop();
  }
  arrived_.notify_all();
}

void MjpegHttpCamera::failed(const std::string& why) {
  std::lock_guard lock(mutex_);
  state_.ok = false;
  state_.error = request_.source + ": " + why;
}

bool MjpegHttpCamera::readStream(const std::stop_token& stop) {
  httplib::Client client(url_.host, url_.port);
  client.set_connection_timeout(kConnectTimeoutS);
  // Silence longer than a few frames is a dead stream: reconnect rather than wait forever.
  const double read_timeout = std::max(2.0, 3.0 / request_.fps);
  client.set_read_timeout(static_cast<time_t>(read_timeout),
                          static_cast<time_t>(std::fmod(read_timeout, 1.0) * 1e6));
  if (url_.user) client.set_basic_auth(*url_.user, url_.password.value_or(""));
  {
    std::lock_guard lock(client_mutex_);
    if (stop.stop_requested()) return false;
    client_ = &client;
  }
  // However this connection ends (an exception too), the destructor must not reach it after.
  struct Unregister {
    MjpegHttpCamera& camera;
    ~Unregister() {
      std::lock_guard lock(camera.client_mutex_);
      camera.client_ = nullptr;
    }
  } unregister{*this};
  std::optional<MultipartParser> parser;
  std::string why;
  bool delivered = false;
  const auto on_response = [&](const httplib::Response& response) {
    if (response.status != 200) {
      why = "HTTP " + std::to_string(response.status);
      return false;
    }
    const std::string type = response.get_header_value("Content-Type");
    const auto boundary = multipartBoundary(type);
    if (!boundary) {
      why = "not an MJPEG stream (Content-Type \"" + type + "\", not multipart with a boundary)";
      return false;
    }
    parser.emplace(*boundary, kMaxPartBytes);
    return !stop.stop_requested();
  };
  const auto on_part = [&](MultipartPart&& part) {
    onPart(std::move(part));
    delivered = true;
  };
  const auto on_bytes = [&](const char* data, std::size_t size) {
    if (stop.stop_requested()) return false;
    if (!parser->feed(data, size, on_part)) {
      why = "unreadable stream: " + parser->error();
      return false;
    }
    return !stop.stop_requested();
  };
  const httplib::Result result = client.Get(url_.path, httplib::Headers{}, on_response, on_bytes);
  if (stop.stop_requested()) return delivered;
  if (why.empty()) {
    why = result ? "the stream ended"
                 : "cannot connect or read: " + httplib::to_string(result.error());
  }
  failed(why);
  return delivered;
}

void MjpegHttpCamera::onPart(MultipartPart&& part) {
  const double arrival = clock_.now();
  cv::Mat image;
  try {
    image = decoder_.decode(part.body.data(), part.body.size());
  } catch (const JpegDecodeError& e) {
    // One bad part is skipped; a camera that sends nothing else never becomes ok, and says why.
    std::lock_guard lock(mutex_);
    ++state_.dropped;
    if (!state_.ok) state_.error = request_.source + ": a part is not a usable JPEG: " + e.what();
    return;
  }
  Frame frame;
  // The part itself goes on with its image (recordings store it untouched) when it is what
  // the image shows: not once the image is scaled, nor without its own Huffman tables.
  const bool configured_size = image.cols == request_.width && image.rows == request_.height;
  if (configured_size && jpegHasHuffmanTables(part.body.data(), part.body.size()))
    frame.encoded = std::make_shared<const std::vector<std::uint8_t>>(std::move(part.body));
  // The camera model is built for the configured size; another size is scaled to it.
  if (!configured_size)
    cv::resize(image, image, cv::Size(request_.width, request_.height), 0, 0, cv::INTER_AREA);
  frame.image = std::move(image);
  frame.arrival_s = arrival;
  std::string detail = kNoStampDetail;
  ExposureEstimate exposure;
  const auto header = part.header("x-timestamp");
  const auto stamp = header ? parsePartTimestamp(*header) : std::nullopt;
  if (stamp) {
    const MappedStamp mapped =
        mapper_.map(*stamp, arrival, wallClockOffsetS(clock_), monotonicClockOffsetS(clock_));
    exposure = latency_.exposure(TimestampSource::PartHeader, mapped.rig_s, mapped.uncertainty_s);
    frame.timestamp_source = TimestampSource::PartHeader;
    detail = mapper_.describe();
  } else {
    exposure = latency_.exposure(TimestampSource::Arrival, arrival);
    frame.timestamp_source = TimestampSource::Arrival;
  }
  frame.timestamp_s = exposure.timestamp_s;
  frame.timing_uncertainty_s = exposure.uncertainty_s;

  std::lock_guard lock(mutex_);
  frame.sequence = newest_ ? newest_->sequence + 1 : 1;
  if (newest_ && newest_->sequence > taken_) ++state_.dropped;
  state_.timestamp_source = frame.timestamp_source;
  state_.timestamp_detail = detail;
  state_.timing_uncertainty_s = frame.timing_uncertainty_s;
  newest_ = std::move(frame);
  arrivals_.arrived(state_, arrival);
  arrived_.notify_all();
}

// An exception that escapes a connection (a decoder or OpenCV failure, bad_alloc) must not end
// the reader: it is logged and counted, the camera is reported down, and the reader connects
// again after a backoff.
void MjpegHttpCamera::run(std::stop_token stop) {
  runRestarting(
      stop, failures_, RestartPolicy{backoff_.initial_s, backoff_.max_s},
      [this](std::stop_token s) { reconnect(s); },
      [this](const std::string& what) { failed("reader failed: " + what); });
}

void MjpegHttpCamera::reconnect(std::stop_token stop) {
  double backoff = backoff_.initial_s;
  while (!stop.stop_requested()) {
    if (readStream(stop)) backoff = backoff_.initial_s;
    if (stop.stop_requested()) break;
    std::unique_lock lock(mutex_);
    ++state_.reopen_attempts;
    arrived_.wait_for(lock, stop, std::chrono::duration<double>(backoff), [] { return false; });
    backoff = std::min(backoff * 2, backoff_.max_s);
  }
}

std::optional<Frame> MjpegHttpCamera::newerThan(std::uint64_t after, double timeout_s) {
  std::unique_lock lock(mutex_);
  const bool got = arrived_.wait_for(lock, std::chrono::duration<double>(timeout_s),
                                     [&] { return newest_ && newest_->sequence > after; });
  if (!got) return std::nullopt;
  taken_ = newest_->sequence;
  return newest_;
}

CameraState MjpegHttpCamera::state() const {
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

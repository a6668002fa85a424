// An IP camera's MJPEG over HTTP (multipart/x-mixed-replace, as mjpg-streamer and most IP
// cameras serve it), read part by part with cpp-httplib rather than through OpenCV's FFmpeg
// reader, which hides the part headers and buffers. Each part's X-Timestamp, when given, is
// taken onto the rig's clock (StampMapper) and the camera's latency applied beyond it; a part
// without one is stamped on arrival minus the latency. JPEG decoded by TurboJPEG, and the
// part's bytes kept in the frame so a recording stores them as the camera sent them. A stream
// that fails or ends is reported and reconnected with backoff.
#pragma once

#include <condition_variable>
#include <mutex>
#include <optional>
#include <stop_token>
#include <string>
#include <thread>

#include "vergence/rig/arrival_meter.hpp"
#include "vergence/rig/camera_source.hpp"
#include "vergence/rig/camera_timing.hpp"
#include "vergence/rig/jpeg_decoder.hpp"
#include "vergence/rig/multipart_parser.hpp"
#include "vergence/rig/stamp_mapper.hpp"
#include "vergence/rig/thread_guard.hpp"

namespace httplib {
class Client;
}

namespace vergence::rig {

struct HttpUrl {
  std::string host;
  int port = 80;
  std::string path = "/";  // with its query
  std::optional<std::string> user, password;
};
// "http://[user:password@]host[:port][/path[?query]]"; nullopt for anything else (https too:
// this build's cpp-httplib has no TLS, OpenCV reads those).
std::optional<HttpUrl> parseHttpUrl(const std::string& url);

// A part's X-Timestamp ("1718000000.123456"); nullopt unless it is a finite number.
std::optional<double> parsePartTimestamp(const std::string& value);

class MjpegHttpCamera final : public CameraSource {
 public:
  // A part above this is refused as a broken stream (a 640x480 JPEG is 30-100 kB).
  static constexpr std::size_t kMaxPartBytes = 16 * 1024 * 1024;

  // `request.source` must be accepted by parseHttpUrl (std::invalid_argument otherwise).
  MjpegHttpCamera(CameraRequest request, const Clock& clock, BackoffPolicy backoff = {});
  ~MjpegHttpCamera() override;
  MjpegHttpCamera(const MjpegHttpCamera&) = delete;
  MjpegHttpCamera& operator=(const MjpegHttpCamera&) = delete;

  std::optional<Frame> newerThan(std::uint64_t after, double timeout_s) override;
  CameraState state() const override;
  void setLatencyS(std::optional<double> latency_s) override { latency_.set(latency_s); }

 private:
  void run(std::stop_token stop);
  void reconnect(std::stop_token stop);
  // One connection, read until it fails, ends or a stop is asked; true if it gave a frame.
  bool readStream(const std::stop_token& stop);
  void onPart(MultipartPart&& part);
  void failed(const std::string& why);

  CameraRequest request_;
  HttpUrl url_;
  const Clock& clock_;
  BackoffPolicy backoff_;
  CameraLatency latency_;
  JpegDecoder decoder_;  // the reader thread's only
  StampMapper mapper_;   // likewise

  std::mutex client_mutex_;
  httplib::Client* client_ = nullptr;  // the open connection, so the destructor can end it

  mutable std::mutex mutex_;
  std::condition_variable_any arrived_;
  std::optional<Frame> newest_;
  std::uint64_t taken_ = 0;
  CameraState state_;
  ArrivalMeter arrivals_;  // ok, frames and fps of state_
  FailureLog failures_;
  std::jthread thread_;  // last: it uses everything above
};

}  // namespace vergence::rig

// An IP camera's MJPEG over HTTP read part by part: a loopback server sends parts with or
// without X-Timestamp (on our wall clock, or on a camera clock of its own), and each frame's
// exposure estimate follows the stamp and the camera's latency; bad streams are named; a
// recording keeps the parts' bytes as they were served.
#include <gtest/gtest.h>
#include <httplib.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <thread>
#include <vector>

#include "unit/recording_test_support.hpp"
#include "vergence/record/recorder.hpp"
#include "vergence/rig/camera_source.hpp"
#include "vergence/rig/clock.hpp"
#include "vergence/rig/mjpeg_http_camera.hpp"
#include "vergence/rig/recording.hpp"

namespace vergence::rig {
namespace {

template <typename Predicate>
bool eventually(Predicate done, double limit_s = 20) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(limit_s);
  while (std::chrono::steady_clock::now() < end) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return done();
}

enum class Stamps { None, WallClockLate, CameraClock };

// An IP camera on loopback: part i is a flat grey image of level 20 i + 10 (so a frame says
// which part it was) and, as asked, the X-Timestamp it was sent with.
class FakeIpCamera {
 public:
  explicit FakeIpCamera(
      Stamps stamps, std::string content_type = "multipart/x-mixed-replace;boundary=--myboundary")
      : stamps_(stamps) {
    server_.Get(
        "/video.mjpg", [this, content_type](const httplib::Request&, httplib::Response& res) {
          res.set_content_provider(content_type, [this](std::size_t, httplib::DataSink& sink) {
            return sendPart(sink);
          });
        });
    server_.Get("/page", [](const httplib::Request&, httplib::Response& res) {
      res.set_content("<html>", "text/html");
    });
    // Bound and listening here: a connection waits in the backlog until the thread accepts it.
    port_ = server_.bind_to_any_port("127.0.0.1");
    thread_ = std::jthread([this] { server_.listen_after_bind(); });
  }
  ~FakeIpCamera() {
    stopping_ = true;
    server_.stop();
  }

  std::string url(const std::string& path = "/video.mjpg") const {
    return "http://127.0.0.1:" + std::to_string(port_) + path;
  }
  // The stamp part `index` carried.
  double stampOf(int index) {
    std::lock_guard lock(mutex_);
    return sent_.at(static_cast<std::size_t>(index));
  }
  // The JPEG bytes part `index` carried (the same for every round of the parts).
  std::vector<std::uint8_t> jpegOf(int index) {
    std::lock_guard lock(mutex_);
    return served_.at(static_cast<std::size_t>(index));
  }

 private:
  bool sendPart(httplib::DataSink& sink) {
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
    if (stopping_) return false;
    int index = 0;
    double stamp = 0;
    {
      std::lock_guard lock(mutex_);
      const std::uint64_t n = count_++;
      index = static_cast<int>(n % sent_.size());
      // 80 ms before it is sent: what a camera's exposure-to-send would be.
      stamp = stamps_ == Stamps::CameraClock ? 5000.0 + 0.04 * static_cast<double>(n)
                                             : wallClockNowS() - 0.08;
      sent_[static_cast<std::size_t>(index)] = stamp;
    }
    std::vector<std::uint8_t> jpeg;
    cv::imencode(".jpg", cv::Mat(48, 64, CV_8UC3, cv::Scalar::all(20 * index + 10)), jpeg);
    {
      std::lock_guard lock(mutex_);
      served_[static_cast<std::size_t>(index)] = jpeg;
    }
    char header[160];
    int n = 0;
    if (stamps_ == Stamps::None) {
      n = std::snprintf(header, sizeof header,
                        "--myboundary\r\nContent-Type: image/jpeg\r\nContent-Length: %zu\r\n\r\n",
                        jpeg.size());
    } else {
      n = std::snprintf(header, sizeof header,
                        "--myboundary\r\nContent-Type: image/jpeg\r\nContent-Length: "
                        "%zu\r\nX-Timestamp: %.6f\r\n\r\n",
                        jpeg.size(), stamp);
    }
    std::string part(header, static_cast<std::size_t>(n));
    part.append(reinterpret_cast<const char*>(jpeg.data()), jpeg.size());
    part += "\r\n";
    return sink.write(part.data(), part.size());
  }

  Stamps stamps_;
  httplib::Server server_;
  int port_ = 0;
  std::atomic<bool> stopping_{false};
  std::mutex mutex_;
  std::uint64_t count_ = 0;
  std::array<double, 12> sent_{};
  std::array<std::vector<std::uint8_t>, 12> served_;
  std::jthread thread_;
};

int partIndex(const Frame& frame) {
  return static_cast<int>(std::lround((frame.image.at<cv::Vec3b>(10, 10)[0] - 10) / 20.0));
}

TEST(CaptureMjpegHttp, UrlsAreParsedWithCredentialsPortAndQuery) {
  const auto url = parseHttpUrl("http://admin:se:cret@10.0.0.5:8081/?action=stream");
  ASSERT_TRUE(url);
  EXPECT_EQ(url->host, "10.0.0.5");
  EXPECT_EQ(url->port, 8081);
  EXPECT_EQ(url->path, "/?action=stream");
  EXPECT_EQ(url->user, "admin");
  EXPECT_EQ(url->password, "se:cret");
  const auto plain = parseHttpUrl("HTTP://cam");
  ASSERT_TRUE(plain);
  EXPECT_EQ(plain->port, 80);
  EXPECT_EQ(plain->path, "/");
  EXPECT_FALSE(plain->user);
  EXPECT_EQ(parseHttpUrl("http://[::1]:9000/v")->host, "::1");
  EXPECT_FALSE(parseHttpUrl("https://cam/video"));
  EXPECT_FALSE(parseHttpUrl("http://cam:99999/"));
  EXPECT_FALSE(parseHttpUrl("http://cam:80x/"));
  EXPECT_FALSE(parseHttpUrl("http://:80/"));
  EXPECT_FALSE(parseHttpUrl("rtsp://cam/"));
  EXPECT_EQ(parsePartTimestamp("1718000000.123456"), 1718000000.123456);
  EXPECT_FALSE(parsePartTimestamp("soon"));
  EXPECT_FALSE(parsePartTimestamp("12.5s"));
  EXPECT_FALSE(parsePartTimestamp("inf"));
}

TEST(CaptureMjpegHttp, AWallClockStampIsTheExposureAndTheLatencyComesOnTop) {
  FakeIpCamera ip(Stamps::WallClockLate);
  SteadyClock clock;
  auto camera = makeCameraSource({ip.url(), 64, 48, 30, 0.01}, clock);
  ASSERT_NE(dynamic_cast<MjpegHttpCamera*>(camera.get()), nullptr)
      << "http:// is read part by part";
  std::uint64_t last = 0;
  for (int i = 0; i < 4; ++i) {
    auto frame = camera->newerThan(last, 10.0);
    ASSERT_TRUE(frame) << camera->state().error;
    last = frame->sequence;
    EXPECT_EQ(frame->timestamp_source, TimestampSource::PartHeader);
    EXPECT_EQ(frame->image.size(), cv::Size(64, 48));
    // The part's own stamp, on the rig's clock, minus the configured 10 ms.
    const double stamp_on_rig = ip.stampOf(partIndex(*frame)) - wallClockOffsetS(clock);
    EXPECT_NEAR(frame->timestamp_s, stamp_on_rig - 0.01, 1e-3);
    EXPECT_LT(frame->timestamp_s, frame->arrival_s);
    EXPECT_DOUBLE_EQ(frame->timing_uncertainty_s,
                     StampMapper::kSameClockUncertaintyS + kKnownLatencyUncertaintyS);
  }
  const CameraState state = camera->state();
  EXPECT_TRUE(state.ok) << state.error;
  EXPECT_EQ(state.timestamp_source, TimestampSource::PartHeader);
  EXPECT_EQ(state.timestamp_detail, "X-Timestamp on our wall clock");
  EXPECT_EQ(state.latency_origin, LatencyOrigin::Configured);
}

TEST(CaptureMjpegHttp, PartsWithoutAStampAreTakenOnArrivalMinusTheLatency) {
  FakeIpCamera ip(Stamps::None);
  SteadyClock clock;
  auto camera = makeCameraSource({ip.url(), 32, 24, 30, {}}, clock);
  auto frame = camera->newerThan(0, 10.0);
  ASSERT_TRUE(frame) << camera->state().error;
  EXPECT_EQ(frame->timestamp_source, TimestampSource::Arrival);
  EXPECT_DOUBLE_EQ(frame->timestamp_s, frame->arrival_s);
  EXPECT_DOUBLE_EQ(frame->timing_uncertainty_s, kUnknownArrivalLatencyUncertaintyS);
  EXPECT_EQ(frame->image.size(), cv::Size(32, 24));  // scaled to the configured size
  EXPECT_FALSE(frame->encoded) << "a scaled image is not the part's JPEG any more";
  camera->setLatencyS(0.15);
  const std::uint64_t set_after = frame->sequence + 1;  // one may already be waiting
  ASSERT_TRUE(eventually([&] {
    frame = camera->newerThan(frame->sequence, 1.0);
    return frame && frame->sequence > set_after;
  }));
  EXPECT_NEAR(frame->timestamp_s, frame->arrival_s - 0.15, 1e-9);
  EXPECT_EQ(camera->state().latency_origin, LatencyOrigin::Measured);
  EXPECT_EQ(camera->state().timestamp_source, TimestampSource::Arrival);
}

TEST(CaptureMjpegHttp, ACameraClockOfItsOwnIsMappedByTheOffsetLearntFromArrivals) {
  FakeIpCamera ip(Stamps::CameraClock);
  SteadyClock clock;
  auto camera = makeCameraSource({ip.url(), 64, 48, 30, {}}, clock);
  std::uint64_t last = 0;
  double previous = -1;
  for (int i = 0; i < 5; ++i) {
    auto frame = camera->newerThan(last, 10.0);
    ASSERT_TRUE(frame) << camera->state().error;
    last = frame->sequence;
    EXPECT_EQ(frame->timestamp_source, TimestampSource::PartHeader);
    EXPECT_LE(frame->timestamp_s, frame->arrival_s);
    EXPECT_GT(frame->timestamp_s, previous);
    previous = frame->timestamp_s;
  }
  EXPECT_NE(camera->state().timestamp_detail.find("offset learnt from arrivals"), std::string::npos)
      << camera->state().timestamp_detail;
}

TEST(CaptureMjpegHttp, WhatIsNotAnMjpegStreamIsNamedAndRetried) {
  FakeIpCamera ip(Stamps::None);
  SteadyClock clock;
  auto page = makeCameraSource({ip.url("/page"), 64, 48, 30, {}}, clock, {0.05, 0.2});
  auto missing = makeCameraSource({ip.url("/nothing"), 64, 48, 30, {}}, clock, {0.05, 0.2});
  EXPECT_TRUE(eventually(
      [&] { return page->state().reopen_attempts >= 2 && missing->state().reopen_attempts >= 2; }));
  const CameraState page_state = page->state();
  EXPECT_FALSE(page_state.ok);
  EXPECT_NE(page_state.error.find(ip.url("/page")), std::string::npos) << page_state.error;
  EXPECT_NE(page_state.error.find("not an MJPEG stream (Content-Type \"text/html\""),
            std::string::npos)
      << page_state.error;
  EXPECT_NE(missing->state().error.find("HTTP 404"), std::string::npos) << missing->state().error;
  EXPECT_FALSE(page->newerThan(0, 0.05));
}

// The issue: recordings keep the JPEG bytes when the source gave JPEG. Each recorded frame of
// both eyes must be byte for byte the part the IP camera served, not the decoded image
// encoded again.
TEST(CaptureMjpegHttp, ARecordingKeepsThePartsAsServed) {
  FakeIpCamera left_ip(Stamps::None), right_ip(Stamps::WallClockLate);
  SteadyClock clock;
  auto left = makeCameraSource({left_ip.url(), 64, 48, 30, {}}, clock);
  auto right = makeCameraSource({right_ip.url(), 64, 48, 30, {}}, clock);
  testing::TempDir dir;
  RecordingsConfig limits;
  limits.queue_frames = 60;
  record::Recorder recorder(limits, (dir.path() / "recordings").string(), 64, 48);
  const record::StartOutcome started = recorder.start({});
  ASSERT_EQ(started.code, record::StartOutcome::Code::Started) << started.detail;

  constexpr int kFrames = 6;
  std::vector<std::array<std::vector<std::uint8_t>, 2>> served;
  std::uint64_t last_left = 0, last_right = 0;
  for (int n = 0; n < kFrames; ++n) {
    StereoFrame pair;
    auto l = left->newerThan(last_left, 10.0);
    auto r = right->newerThan(last_right, 10.0);
    ASSERT_TRUE(l && r) << left->state().error << " / " << right->state().error;
    last_left = l->sequence;
    last_right = r->sequence;
    EXPECT_TRUE(l->encoded && r->encoded) << "frame " << n << " lost its part's bytes";
    served.push_back({left_ip.jpegOf(partIndex(*l)), right_ip.jpegOf(partIndex(*r))});
    pair.left = std::move(*l);
    pair.right = std::move(*r);
    loop::Annotations annotations;
    annotations.frame = static_cast<std::uint64_t>(n + 1);
    recorder.publish(pair, annotations);
  }
  const auto done = recorder.stop();
  ASSERT_TRUE(done);
  EXPECT_EQ(done->frames, static_cast<std::uint64_t>(kFrames)) << done->stopped_because;

  const auto recording = Recording::open(started.info.folder);
  ASSERT_EQ(recording->frames().size(), static_cast<std::size_t>(kFrames));
  for (std::size_t i = 0; i < served.size(); ++i) {
    for (int eye = 0; eye < 2; ++eye) {
      EXPECT_EQ(*recording->readJpeg(eye, i), served[i][static_cast<std::size_t>(eye)])
          << "frame " << i << ", eye " << eye << ": not the bytes the camera served";
    }
  }
}

TEST(CaptureMjpegHttp, OtherSourcesStayWithOpenCv) {
  SteadyClock clock;
  auto camera = makeCameraSource({"/nonexistent/clip.avi", 64, 48, 30, {}}, clock, {0.05, 0.2});
  EXPECT_EQ(dynamic_cast<MjpegHttpCamera*>(camera.get()), nullptr);
}

}  // namespace
}  // namespace vergence::rig

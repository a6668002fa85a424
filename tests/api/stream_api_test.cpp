// MJPEG streams, snapshots, the mjpg-streamer URLs and Server-Sent Events over loopback; the
// streams also read by OpenCV's VideoCapture (FFmpeg backend), several clients at once.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <set>
#include <thread>

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/videoio.hpp>

#include "api/api_fixture.hpp"
#include "api/test_rigs.hpp"
#include "vergence/rig/clock.hpp"

namespace vergence::testing {
namespace {

using nlohmann::json;

class StreamApi : public SharedServerTest {
 protected:
  static std::string url(const std::string& path) { return "http://127.0.0.1:" + std::to_string(port()) + path; }
};

void expectFrames(const MjpegRead& read, std::size_t parts, cv::Size size) {
  ASSERT_EQ(read.status, 200) << read.head;
  EXPECT_EQ(read.content_type, "multipart/x-mixed-replace;boundary=vergenceframe");
  EXPECT_EQ(read.head.rfind("--vergenceframe\r\n", 0), 0u) << "the boundary line comes before the first part";
  ASSERT_TRUE(read.error.empty()) << read.error;
  ASSERT_EQ(read.parts.size(), parts);
  std::optional<double> previous;
  for (const MjpegPart& part : read.parts) {
    EXPECT_EQ(part.content_type, "image/jpeg");
    EXPECT_EQ(part.content_length, part.jpeg.size());
    ASSERT_TRUE(part.timestamp.has_value());
    if (previous) {
      EXPECT_GT(*part.timestamp, *previous) << "each part is a newer frame";
    }
    previous = part.timestamp;
    const cv::Mat image = decodeJpeg(part.jpeg);
    ASSERT_FALSE(image.empty());
    EXPECT_EQ(image.size(), size);
  }
}

TEST_F(StreamApi, EachEyeStreamsDecodableFramesOfTheCameraSize) {
  expectFrames(readMjpeg(port(), "/stream/left.mjpg", 3), 3, {320, 240});
  expectFrames(readMjpeg(port(), "/stream/right.mjpg", 3), 3, {320, 240});
}

// mjpg-streamer's convention: X-Timestamp is Unix time in seconds, of the view's own eye's
// exposure, so a reader elsewhere can compare it with its own clock (a monotonic stamp would
// be uptime).
TEST_F(StreamApi, PartsAndSnapshotsAreStampedWithTheExposureInWallClockSeconds) {
  for (const std::string path : {"/stream/left.mjpg", "/stream/right.mjpg", "/stream/stereo.mjpg"}) {
    const MjpegRead read = readMjpeg(port(), path, 2);
    ASSERT_EQ(read.parts.size(), 2u) << path << read.error;
    const double now = rig::wallClockNowS();
    for (const MjpegPart& part : read.parts) {
      ASSERT_TRUE(part.timestamp) << path;
      EXPECT_LE(*part.timestamp, now) << path << ": exposed before it was read";
      EXPECT_GT(*part.timestamp, now - 600) << path << ": not wall-clock seconds";
    }
  }
  const JsonReply snapshot = request(port(), "GET", "/snapshot/right.jpg");
  ASSERT_EQ(snapshot.status, 200);
  const auto stamp = snapshot.headers.find("X-Timestamp");
  ASSERT_NE(stamp, snapshot.headers.end());
  EXPECT_NEAR(std::stod(stamp->second), rig::wallClockNowS(), 600);
  EXPECT_NE(stamp->second.find('.'), std::string::npos) << "microseconds, as mjpg-streamer sends them";
}

TEST_F(StreamApi, TheStatusSaysWhereEachCamerasTimestampsComeFrom) {
  const JsonReply status = request(port(), "GET", "/api/status");
  ASSERT_EQ(status.status, 200);
  for (const char* eye : {"left", "right"}) {
    const json& camera = status.body["cameras"][eye];
    EXPECT_EQ(camera["timestamp_source"], "simulated") << status.raw;
    EXPECT_EQ(camera["latency_origin"], "unknown");
    EXPECT_TRUE(camera["latency_ms"].is_null());
    EXPECT_EQ(camera["timing_uncertainty_ms"], 0.0);
    EXPECT_FALSE(camera["timestamp_detail"].get<std::string>().empty());
  }
}

TEST_F(StreamApi, StereoIsSideBySideAndWidthScales) {
  expectFrames(readMjpeg(port(), "/stream/stereo.mjpg", 2), 2, {640, 240});
  expectFrames(readMjpeg(port(), "/stream/stereo.mjpg?width=320&quality=50&overlay=1", 2), 2, {320, 120});
  expectFrames(readMjpeg(port(), "/stream/left.mjpg?width=160&fps=10", 2), 2, {160, 120});
}

TEST_F(StreamApi, LowerQualityMakesSmallerParts) {
  const MjpegRead low = readMjpeg(port(), "/stream/left.mjpg?quality=10", 1);
  const MjpegRead high = readMjpeg(port(), "/stream/left.mjpg?quality=95", 1);
  ASSERT_EQ(low.parts.size(), 1u);
  ASSERT_EQ(high.parts.size(), 1u);
  EXPECT_LT(low.parts[0].jpeg.size(), high.parts[0].jpeg.size());
}

TEST_F(StreamApi, BadOptionsAre400NamingTheOption) {
  for (const std::string option : {"quality=0", "quality=abc", "width=3", "fps=0", "overlay=maybe"}) {
    const JsonReply reply = request(port(), "GET", "/stream/left.mjpg?" + option);
    EXPECT_EQ(reply.status, 400) << option;
    const std::string name = option.substr(0, option.find('='));
    EXPECT_NE(reply.body["detail"].get<std::string>().find(name), std::string::npos) << reply.raw;
  }
  EXPECT_EQ(request(port(), "GET", "/snapshot/left.jpg?quality=101").status, 400);
}

TEST_F(StreamApi, SnapshotIsOneJpegOfTheNewestFrame) {
  const JsonReply reply = request(port(), "GET", "/snapshot/left.jpg");
  ASSERT_EQ(reply.status, 200);
  EXPECT_EQ(reply.headers.find("Content-Type")->second, "image/jpeg");
  EXPECT_EQ(decodeJpeg(reply.raw).size(), cv::Size(320, 240));
  EXPECT_EQ(decodeJpeg(request(port(), "GET", "/snapshot/stereo.jpg?width=200").raw).size(), cv::Size(200, 75));
}

TEST_F(StreamApi, MjpgStreamerUrlsAnswer) {
  expectFrames(readMjpeg(port(), "/?action=stream", 2), 2, {320, 240});
  expectFrames(readMjpeg(port(), "/?action=stream&eye=stereo", 1), 1, {640, 240});
  const JsonReply snapshot = request(port(), "GET", "/?action=snapshot&eye=right");
  ASSERT_EQ(snapshot.status, 200);
  EXPECT_EQ(decodeJpeg(snapshot.raw).size(), cv::Size(320, 240));
  EXPECT_EQ(request(port(), "GET", "/?action=dance").status, 400);
  EXPECT_EQ(request(port(), "GET", "/?action=stream&eye=third").status, 400);
}

TEST_F(StreamApi, RootWithoutActionIsTheDashboard) {
  const JsonReply reply = request(port(), "GET", "/");
  ASSERT_EQ(reply.status, 200);
  EXPECT_EQ(reply.headers.find("Content-Type")->second.rfind("text/html", 0), 0u);
  EXPECT_NE(reply.raw.find("app.js"), std::string::npos);
  EXPECT_EQ(request(port(), "GET", "/app.js").status, 200);
  EXPECT_EQ(request(port(), "GET", "/style.css").headers.find("Content-Type")->second.rfind("text/css", 0), 0u);
}

// Four clients on the same options, each frame let through only when all four have the one
// before: they take the same eight frames, and each of those is encoded once for all of them.
TEST(StreamSharing, ClientsOnTheSameOptionsShareOneEncodingPerFrame) {
  const Config config = apiTestConfig();
  auto rig = std::make_unique<GatedRig>(config);
  GatedCameras& gate = rig->gate();
  gate.release();  // the first frame, which startApp waits for
  auto app = startApp(config, std::move(rig));
  const auto eventually = [](const std::function<bool()>& condition) {
    for (int i = 0; i < 400; ++i) {
      if (condition()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(25));
    }
    return false;
  };
  constexpr std::size_t kClients = 4, kParts = 8;
  const hub::HubStats before = app->hub().stats();
  std::array<std::atomic<std::size_t>, kClients> received{};
  std::vector<MjpegRead> reads(kClients);
  {
    std::vector<std::jthread> clients;
    for (std::size_t i = 0; i < kClients; ++i) {
      clients.emplace_back([&, i] {
        reads[i] = readMjpeg(app->port(), "/stream/right.mjpg?quality=61", kParts, [&](const MjpegPart&) { ++received[i]; });
      });
    }
    for (std::size_t part = 1; part < kParts; ++part) {
      ASSERT_TRUE(eventually([&] {
        return std::all_of(received.begin(), received.end(), [&](const auto& n) { return n.load() >= part; });
      })) << "every client has part " << part;
      const auto published = app->hub().stats().published;
      gate.release();
      ASSERT_TRUE(eventually([&] { return app->hub().stats().published > published; }));
    }
  }
  const hub::HubStats after = app->hub().stats();
  std::set<double> distinct_frames;
  for (const auto& read : reads) {
    ASSERT_EQ(read.parts.size(), kParts) << read.error;
    for (std::size_t k = 0; k < kParts; ++k) {
      // Wall-clock stamps: the steady-to-wall offset is read per answer, so the same frame may
      // differ by microseconds between clients; frames are a frame period apart.
      distinct_frames.insert(std::round(*read.parts[k].timestamp * 1000.0));
      EXPECT_NEAR(*read.parts[k].timestamp, *reads[0].parts[k].timestamp, 1e-3)
          << "all clients took the same frames";
    }
  }
  EXPECT_EQ(distinct_frames.size(), kParts);
  EXPECT_EQ(after.encodes - before.encodes, kParts) << "one encoding per frame for the four clients";
}

// Frame numbers of the status events in an SSE text.
std::vector<std::uint64_t> eventFrames(const std::string& text) {
  std::vector<std::uint64_t> frames;
  for (auto pos = text.find("event: status\ndata: "); pos != std::string::npos;
       pos = text.find("event: status\ndata: ", pos + 1)) {
    const auto start = pos + 20;
    const auto end = text.find('\n', start);
    if (end == std::string::npos) break;
    const json status = json::parse(text.substr(start, end - start));
    EXPECT_TRUE(status.contains("servos"));
    frames.push_back(status["frame"].get<std::uint64_t>());
  }
  return frames;
}

TEST_F(StreamApi, EventsCarryTheStatusAsTheLoopRuns) {
  httplib::Client client("127.0.0.1", port());
  std::string text;
  std::string content_type;
  client.Get(
      "/api/events",
      [&](const httplib::Response& r) {
        content_type = r.get_header_value("Content-Type");
        return r.status == 200;
      },
      [&](const char* data, std::size_t length) {
        text.append(data, length);
        const auto frames = eventFrames(text);
        // Until three new cycles have been reported (bounded by a number of events).
        return frames.size() < 60 && (frames.size() < 4 || frames.back() < frames.front() + 3);
      });
  EXPECT_EQ(content_type, "text/event-stream");
  EXPECT_EQ(text.rfind("retry: ", 0), 0u);
  const auto frames = eventFrames(text);
  ASSERT_GE(frames.size(), 4u);
  // One event per cycle, plus a heartbeat repeating the last one while the loop is slow.
  for (std::size_t i = 1; i < frames.size(); ++i) EXPECT_GE(frames[i], frames[i - 1]);
  EXPECT_GE(frames.back(), frames.front() + 3);
}

TEST_F(StreamApi, OpenCvReadsEveryStream) {
  for (const auto& [path, size] : {std::pair{"/stream/left.mjpg", cv::Size(320, 240)},
                                   std::pair{"/stream/stereo.mjpg?width=480", cv::Size(480, 180)},
                                   std::pair{"/?action=stream&eye=right", cv::Size(320, 240)}}) {
    cv::VideoCapture capture(url(path), cv::CAP_FFMPEG);
    ASSERT_TRUE(capture.isOpened()) << path;
    for (int i = 0; i < 5; ++i) {
      cv::Mat frame;
      ASSERT_TRUE(capture.read(frame)) << path << " frame " << i;
      EXPECT_EQ(frame.size(), size) << path;
    }
  }
}

TEST_F(StreamApi, SeveralOpenCvClientsAtOnce) {
  std::vector<int> decoded(4, 0);
  {
    std::vector<std::jthread> clients;
    for (std::size_t i = 0; i < decoded.size(); ++i) {
      clients.emplace_back([&, i] {
        cv::VideoCapture capture(url(i % 2 ? "/stream/left.mjpg" : "/stream/stereo.mjpg"), cv::CAP_FFMPEG);
        cv::Mat frame;
        for (int n = 0; n < 10 && capture.read(frame); ++n) {
          if (frame.cols == (i % 2 ? 320 : 640) && frame.rows == 240) ++decoded[i];
        }
      });
    }
  }
  for (std::size_t i = 0; i < decoded.size(); ++i) EXPECT_EQ(decoded[i], 10) << "client " << i;
}

}  // namespace
}  // namespace vergence::testing

namespace vergence::testing {
namespace {

// A client that asks for a stream and never reads: the server's writes to it back up, yet the
// other clients get their frames and the loop goes on.
TEST_F(StreamApi, AStalledClientHoldsUpNobody) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  const int small = 4096;
  ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(port()));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  const std::string get = "GET /stream/stereo.mjpg?quality=95 HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
  ASSERT_EQ(::send(fd, get.data(), get.size(), 0), static_cast<ssize_t>(get.size()));
  const auto frame_before = request(port(), "GET", "/api/status").body["frame"].get<std::uint64_t>();
  expectFrames(readMjpeg(port(), "/stream/left.mjpg", 6), 6, {320, 240});
  EXPECT_GT(request(port(), "GET", "/api/status").body["frame"].get<std::uint64_t>(), frame_before);
  ::close(fd);
}

}  // namespace
}  // namespace vergence::testing

// The recorder on its own (no loop): frames go to disk as they came (JPEG bytes untouched,
// others encoded once), one log line each; start/stop/busy; the time, size and disk limits
// stop it by themselves; a full queue drops frames and counts them; secrets stay out.
#include "vergence/record/recorder.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "unit/recording_test_support.hpp"
#include "vergence/record/session_document.hpp"
#include "vergence/rig/jpeg_decoder.hpp"
#include "vergence/rig/recording.hpp"

namespace vergence::testing {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

rig::StereoFrame stereoFrame(int n, double t_s, bool jpeg) {
  rig::StereoFrame frame;
  frame.left.image = testImage(64, 48, 2 * n);
  frame.right.image = testImage(64, 48, 2 * n + 1);
  frame.left.timestamp_s = t_s;
  frame.right.timestamp_s = t_s + 0.002;
  frame.left.sequence = frame.right.sequence = static_cast<std::uint64_t>(n + 1);
  if (jpeg) {
    frame.left.encoded = std::make_shared<const std::vector<std::uint8_t>>(testJpeg(64, 48, 2 * n));
    frame.right.encoded =
        std::make_shared<const std::vector<std::uint8_t>>(testJpeg(64, 48, 2 * n + 1));
  }
  return frame;
}

loop::Annotations annotations(int n) {
  loop::Annotations a;
  a.frame = static_cast<std::uint64_t>(n + 1);
  a.mode = "gradual";
  a.processed = n % 3 != 0;
  a.targets_qus = {5984, 5990, 6100 + n, 5900};
  a.predicted_deg = {0.0, 0.1, 2.5, -1.5};
  a.faces[1] = loop::FaceBox{cv::Rect2d(5, 6, 30, 31), cv::Point2d(20.25, 21.5), true, 1.0};
  a.depth_mm = 700.0 + n;
  return a;
}

// Waits (bounded) until the recorder has no running recording.
bool waitStopped(const record::Recorder& recorder) {
  for (int i = 0; i < 1000 && recorder.current(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  return !recorder.current();
}

// Publishes frames n.. paced so the queue never fills, until `count` or the recording stops.
int publishPaced(record::Recorder& recorder, int count, double start_s = 0, bool jpeg = true) {
  int n = 0;
  for (; n < count && recorder.current(); ++n) {
    recorder.publish(stereoFrame(n, start_s + n / 30.0, jpeg), annotations(n));
    for (int i = 0; i < 500 && recorder.current() &&
                    recorder.current()->frames < static_cast<std::uint64_t>(n + 1);
         ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
  return n;
}

RecordingsConfig limits() {
  RecordingsConfig c;
  c.queue_frames = 60;
  return c;
}

TEST(Recorder, WritesTheFramesAsTheyCameAndTheDecisions) {
  TempDir dir;
  record::Recorder recorder(limits(), (dir.path() / "recordings").string(), 64, 48);
  const record::StartOutcome started = recorder.start({});
  ASSERT_EQ(started.code, record::StartOutcome::Code::Started) << started.detail;
  EXPECT_TRUE(fs::path(started.info.folder).is_absolute());
  EXPECT_EQ(fs::path(started.info.folder).filename(), started.info.id);
  // Frames 0..3 came as JPEG from their source, 4..7 as pixels only.
  for (int n = 0; n < 8; ++n)
    recorder.publish(stereoFrame(n, 5.0 + n / 30.0, n < 4), annotations(n));
  const auto done = recorder.stop();
  ASSERT_TRUE(done);
  EXPECT_EQ(done->stopped_because, "stopped");
  EXPECT_EQ(done->frames, 8u);
  EXPECT_EQ(done->dropped, 0u);
  EXPECT_NEAR(done->seconds, 7 / 30.0, 1e-9);
  EXPECT_FALSE(recorder.current());

  const auto recording = rig::Recording::open(started.info.folder);
  ASSERT_EQ(recording->frames().size(), 8u);
  rig::JpegDecoder decoder;
  for (std::size_t i = 0; i < 8; ++i) {
    const int n = static_cast<int>(i);
    const auto left = recording->readJpeg(0, i);
    if (n < 4) {
      EXPECT_EQ(*left, testJpeg(64, 48, 2 * n))
          << "a source's JPEG is written untouched, frame " << n;
    } else {
      const cv::Mat decoded = decoder.decode(left->data(), left->size());
      EXPECT_LT(cv::norm(decoded, testImage(64, 48, 2 * n), cv::NORM_INF), 60)
          << "encoded once, frame " << n;
    }
    const rig::RecordedFrame& f = recording->frames()[i];
    EXPECT_DOUBLE_EQ(f.eyes[0].t_s, 5.0 + n / 30.0);
    EXPECT_DOUBLE_EQ(f.eyes[1].t_s, 5.0 + n / 30.0 + 0.002);
    EXPECT_EQ(f.frame, static_cast<std::uint64_t>(n + 1));
    EXPECT_EQ(f.mode, "gradual");
    EXPECT_EQ(f.processed, n % 3 != 0);
    EXPECT_EQ(f.targets_qus[2], 6100 + n);
    EXPECT_DOUBLE_EQ(f.predicted_deg[3], -1.5);
    EXPECT_FALSE(f.faces[0]);
    ASSERT_TRUE(f.faces[1]);
    EXPECT_DOUBLE_EQ(f.faces[1]->centre.x, 20.25);
    EXPECT_DOUBLE_EQ(f.faces[1]->box.height, 31);
    EXPECT_DOUBLE_EQ(*f.depth_mm, 700.0 + n);
  }
  // The listing agrees with the folder.
  const auto listed = recorder.catalog().find(started.info.id);
  ASSERT_TRUE(listed);
  std::int64_t bytes = 0;
  for (const auto& entry : fs::directory_iterator(started.info.folder))
    bytes += static_cast<std::int64_t>(entry.file_size());
  EXPECT_EQ(listed->bytes, bytes);
  EXPECT_EQ(listed->frames, 8u);
  EXPECT_NEAR(listed->seconds, 7 / 30.0, 1e-9);
  const auto session =
      nlohmann::json::parse(readText(fs::path(started.info.folder) / "session.json"));
  EXPECT_EQ(session["summary"]["frames"], 8);
  EXPECT_EQ(session["summary"]["stopped_because"], "stopped");
}

TEST(Recorder, OneAtATime) {
  TempDir dir;
  record::Recorder recorder(limits(), dir.path().string(), 64, 48);
  EXPECT_FALSE(recorder.stop());
  const auto first = recorder.start({});
  ASSERT_EQ(first.code, record::StartOutcome::Code::Started);
  const auto second = recorder.start({});
  EXPECT_EQ(second.code, record::StartOutcome::Code::Busy);
  EXPECT_EQ(second.info.id, first.info.id);
  ASSERT_TRUE(recorder.stop());
  EXPECT_FALSE(recorder.stop());
  // The next one gets a folder of its own, even within the same second.
  const auto third = recorder.start({});
  ASSERT_EQ(third.code, record::StartOutcome::Code::Started);
  EXPECT_NE(third.info.id, first.info.id);
  recorder.stop();
  EXPECT_EQ(recorder.list().size(), 2u);
}

TEST(Recorder, NothingIsQueuedWhileNotRecording) {
  TempDir dir;
  record::Recorder recorder(limits(), dir.path().string(), 64, 48);
  recorder.publish(stereoFrame(0, 1.0, true), annotations(0));
  const auto started = recorder.start({});
  ASSERT_EQ(started.code, record::StartOutcome::Code::Started);
  const auto done = recorder.stop();
  ASSERT_TRUE(done);
  EXPECT_EQ(done->frames, 0u);
}

TEST(Recorder, TheTimeLimitStopsIt) {
  TempDir dir;
  RecordingsConfig c = limits();
  c.max_seconds = 1.0;
  record::Recorder recorder(c, dir.path().string(), 64, 48);
  ASSERT_EQ(recorder.start({}).code, record::StartOutcome::Code::Started);
  // 2 s of frames at 30 per second: those up to 1.0 s after the first are kept.
  for (int n = 0; n < 60; ++n)
    recorder.publish(stereoFrame(n, 3.0 + n / 30.0, true), annotations(n));
  ASSERT_TRUE(waitStopped(recorder));
  const auto last = recorder.lastFinished();
  ASSERT_TRUE(last);
  EXPECT_EQ(last->stopped_because, "max_seconds");
  EXPECT_EQ(last->frames, 31u);
  EXPECT_LE(last->seconds, 1.0);
  EXPECT_EQ(rig::Recording::open(last->folder)->frames().size(), 31u);
}

TEST(Recorder, ALowerTimeLimitForOneRecording) {
  TempDir dir;
  record::Recorder recorder(limits(), dir.path().string(), 64, 48);
  record::StartRequest request;
  request.max_seconds = 0.2;
  ASSERT_EQ(recorder.start(request).code, record::StartOutcome::Code::Started);
  for (int n = 0; n < 30; ++n) recorder.publish(stereoFrame(n, n / 30.0, true), annotations(n));
  ASSERT_TRUE(waitStopped(recorder));
  EXPECT_EQ(recorder.lastFinished()->stopped_because, "max_seconds");
  EXPECT_EQ(recorder.lastFinished()->frames, 7u);  // 0 .. 6/30 s
}

TEST(Recorder, TheSizeLimitStopsItBeforeItIsPassed) {
  TempDir dir;
  record::Recorder recorder(limits(), dir.path().string(), 64, 48);
  record::StartRequest request;
  request.max_bytes = 40000;
  const auto started = recorder.start(request);
  ASSERT_EQ(started.code, record::StartOutcome::Code::Started);
  const int published = publishPaced(recorder, 1000);
  ASSERT_TRUE(waitStopped(recorder));
  const auto last = recorder.lastFinished();
  EXPECT_EQ(last->stopped_because, "max_bytes");
  EXPECT_GT(last->frames, 3u);
  EXPECT_LT(static_cast<int>(last->frames), published + 1);
  EXPECT_LE(last->bytes, 40000);
  std::int64_t bytes = 0;
  for (const auto& entry : fs::directory_iterator(last->folder))
    bytes += static_cast<std::int64_t>(entry.file_size());
  EXPECT_LE(bytes, 40000) << "the folder as it is on disk, summary included";
  EXPECT_EQ(rig::Recording::open(last->folder)->frames().size(), last->frames);
}

TEST(Recorder, TheDiskLimitCountsEveryRecording) {
  TempDir dir;
  RecordingsConfig c = limits();
  c.max_total_bytes = 200000;
  record::Recorder recorder(c, dir.path().string(), 64, 48);
  // An older recording takes most of the room.
  fs::create_directories(dir.path() / "old");
  writeText(dir.path() / "old" / "session.json", "{}");
  writeText(dir.path() / "old" / "left.mjpeg", std::string(100000, 'x'));
  ASSERT_EQ(recorder.start({}).code, record::StartOutcome::Code::Started);
  publishPaced(recorder, 2000);
  ASSERT_TRUE(waitStopped(recorder));
  EXPECT_EQ(recorder.lastFinished()->stopped_because, "max_total_bytes");
  EXPECT_LE(recorder.catalog().totalBytes(), 200000);
  // Now there is no room for another.
  writeText(dir.path() / "old" / "right.mjpeg", std::string(40000, 'x'));
  const auto refused = recorder.start({});
  EXPECT_EQ(refused.code, record::StartOutcome::Code::Full);
  EXPECT_THAT(refused.detail, HasSubstr("recordings.max_total_bytes 200000"));
}

TEST(Recorder, AFullQueueDropsFramesAndCountsThem) {
  TempDir dir;
  RecordingsConfig c = limits();
  c.queue_frames = 1;
  record::Recorder recorder(c, dir.path().string(), 64, 48);
  ASSERT_EQ(recorder.start({}).code, record::StartOutcome::Code::Started);
  // Published as fast as the loop could; each needs an encode on the writer's side.
  for (int n = 0; n < 300; ++n) recorder.publish(stereoFrame(n, n / 30.0, false), annotations(n));
  const auto done = recorder.stop();
  ASSERT_TRUE(done);
  EXPECT_EQ(done->frames + done->dropped, 300u);
  EXPECT_GT(done->dropped, 0u);
  const auto session = nlohmann::json::parse(readText(fs::path(done->folder) / "session.json"));
  EXPECT_EQ(session["summary"]["dropped"], done->dropped);
}

TEST(Recorder, AFolderThatCannotBeMadeIsReported) {
  TempDir dir;
  writeText(dir.path() / "file", "not a folder");
  record::Recorder recorder(limits(), (dir.path() / "file" / "recordings").string(), 64, 48);
  const auto outcome = recorder.start({});
  EXPECT_EQ(outcome.code, record::StartOutcome::Code::Failed);
  EXPECT_THAT(outcome.detail, HasSubstr("file/recordings"));
}

TEST(Recorder, TheSessionHoldsTheConfigurationWithoutSecrets) {
  TempDir dir;
  record::Recorder recorder(limits(), dir.path().string(), 64, 48);
  recorder.setCalibrationSource([] { return nlohmann::json{{"fx", 321.0}}; });
  record::StartRequest request;
  request.config.control.mode = "gradual";
  request.config.rig.baseline_mm = 123.0;
  const auto started = recorder.start(request);
  ASSERT_EQ(started.code, record::StartOutcome::Code::Started);
  const auto session =
      nlohmann::json::parse(readText(fs::path(started.info.folder) / "session.json"));
  EXPECT_EQ(session["format"], 1);
  EXPECT_EQ(session["config"]["control"]["mode"], "gradual");
  EXPECT_EQ(session["config"]["rig"]["baseline_mm"], 123.0);
  EXPECT_EQ(session["calibration"]["fx"], 321.0);
  EXPECT_EQ(session["frame_size"]["width"], 64);
  EXPECT_TRUE(session["summary"].is_null());
  recorder.stop();
}

TEST(RedactSecrets, RemovesSecretsAtEveryDepthAndKeepsTheirFilePaths) {
  const nlohmann::json config = {
      {"http",
       {{"bind", "127.0.0.1"}, {"token", "s3cret-token"}, {"token_file", "/etc/vergence/token"}}},
      {"mqtt",
       {{"host", "broker"}, {"password", "pw"}, {"password_file", "/run/pw"}, {"api_secret", "x"}}},
      {"list", {{{"access_token", "t"}, {"keep", 1}}}},
      {"cameras", {{"left", "http://admin:hunter2@10.0.0.5:8080/video?x=a@b"}, {"right", "sim"}}}};
  const nlohmann::json clean = record::redactSecrets(config);
  const std::string text = clean.dump();
  EXPECT_EQ(text.find("s3cret-token"), std::string::npos);
  EXPECT_FALSE(clean["http"].contains("token"));
  EXPECT_EQ(clean["http"]["token_file"], "/etc/vergence/token");
  EXPECT_FALSE(clean["mqtt"].contains("password"));
  EXPECT_FALSE(clean["mqtt"].contains("api_secret"));
  EXPECT_EQ(clean["mqtt"]["password_file"], "/run/pw");
  EXPECT_FALSE(clean["list"][0].contains("access_token"));
  EXPECT_EQ(clean["list"][0]["keep"], 1);
  EXPECT_EQ(text.find("hunter2"), std::string::npos);
  EXPECT_EQ(clean["cameras"]["left"], "http://10.0.0.5:8080/video?x=a@b") << "a URL without its credentials";
  EXPECT_EQ(clean["cameras"]["right"], "sim");
}

}  // namespace
}  // namespace vergence::testing

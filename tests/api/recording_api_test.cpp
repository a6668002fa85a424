// /api/recordings against a whole server on the simulated rig: start (201, folder absolute),
// 409 while one runs, stop (200, then 404), the listing's numbers against the files on disk,
// the limits stopping a recording by themselves, the disk limit (507), deletion, bad bodies.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "api/api_fixture.hpp"
#include "unit/recording_test_support.hpp"
#include "vergence/rig/recording.hpp"

namespace vergence::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using ::testing::HasSubstr;

class RecordingApi : public ::testing::Test {
 protected:
  void start(const std::function<void(Config&)>& adjust = {}) {
    Config config = apiTestConfig();
    config.state.dir = (dir_.path() / "state").string();
    if (adjust) adjust(config);
    app_ = startApp(config);
  }
  int port() const { return app_->port(); }
  // Waits (bounded) until the running recording has `frames` frames.
  bool waitFrames(std::uint64_t frames) {
    for (int i = 0; i < 1200; ++i) {
      const JsonReply list = request(port(), "GET", "/api/recordings");
      if (list.body["current"].is_object() &&
          list.body["current"]["frames"].get<std::uint64_t>() >= frames)
        return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(25));
    }
    return false;
  }
  // Waits (bounded) until no recording runs.
  JsonReply waitIdle() {
    JsonReply list;
    for (int i = 0; i < 1200; ++i) {
      list = request(port(), "GET", "/api/recordings");
      if (list.body["current"].is_null()) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(25));
    }
    return list;
  }
  static std::int64_t folderBytes(const fs::path& folder) {
    std::int64_t bytes = 0;
    for (const auto& entry : fs::directory_iterator(folder))
      bytes += static_cast<std::int64_t>(entry.file_size());
    return bytes;
  }

  TempDir dir_;
  std::unique_ptr<app::Application> app_;
};

TEST_F(RecordingApi, StartConflictStopAndTheListing) {
  start();
  EXPECT_EQ(request(port(), "DELETE", "/api/recordings/current").status, 404);
  const JsonReply started = request(port(), "POST", "/api/recordings");
  ASSERT_EQ(started.status, 201) << started.raw;
  const std::string id = started.body["id"];
  const fs::path folder = started.body["folder"].get<std::string>();
  EXPECT_TRUE(folder.is_absolute());
  EXPECT_EQ(folder, fs::absolute(dir_.path() / "state" / "recordings" / id));
  EXPECT_TRUE(fs::exists(folder / "session.json"));

  const JsonReply again = request(port(), "POST", "/api/recordings");
  EXPECT_EQ(again.status, 409) << again.raw;
  EXPECT_THAT(again.body["detail"].get<std::string>(), HasSubstr(id));

  ASSERT_TRUE(waitFrames(10));
  const JsonReply stopped = request(port(), "DELETE", "/api/recordings/current");
  ASSERT_EQ(stopped.status, 200) << stopped.raw;
  EXPECT_EQ(stopped.body["id"], id);
  EXPECT_EQ(stopped.body["stopped_because"], "stopped");
  EXPECT_EQ(request(port(), "DELETE", "/api/recordings/current").status, 404);

  // The listing's numbers are the files' numbers.
  const JsonReply list = request(port(), "GET", "/api/recordings");
  ASSERT_EQ(list.status, 200);
  ASSERT_EQ(list.body["recordings"].size(), 1u) << list.raw;
  const json entry = list.body["recordings"][0];
  EXPECT_EQ(entry["id"], id);
  EXPECT_EQ(entry["folder"], folder.string());
  EXPECT_FALSE(entry["recording"].get<bool>());
  const auto recording = rig::Recording::open(folder.string());
  EXPECT_EQ(entry["frames"].get<std::size_t>(), recording->frames().size());
  EXPECT_GE(recording->frames().size(), 10u);
  EXPECT_NEAR(entry["seconds"].get<double>(), recording->durationS(), 1e-9);
  EXPECT_GT(entry["seconds"].get<double>(), 0.0);
  EXPECT_EQ(entry["bytes"].get<std::int64_t>(), folderBytes(folder));
  EXPECT_EQ(list.body["total_bytes"].get<std::int64_t>(), folderBytes(folder));
  EXPECT_EQ(stopped.body["frames"], entry["frames"]);

  // What session.json says about the run.
  const json session = json::parse(readText(folder / "session.json"));
  EXPECT_EQ(session["format"], 1);
  EXPECT_EQ(session["frame_size"]["width"], 320);
  EXPECT_EQ(session["config"]["cameras"]["left"], "sim");
  EXPECT_EQ(session["summary"]["frames"], entry["frames"]);
  // The loop's decisions are there, each frame.
  for (const auto& frame : recording->frames()) {
    EXPECT_EQ(frame.mode, "geometric");
    EXPECT_GT(frame.targets_qus[0], 0);
  }
  EXPECT_TRUE(std::any_of(recording->frames().begin(), recording->frames().end(),
                          [](const rig::RecordedFrame& f) { return f.faces[0] && f.depth_mm; }));
}

TEST_F(RecordingApi, WhileRecordingTheListingShowsItLive) {
  start();
  ASSERT_EQ(request(port(), "POST", "/api/recordings").status, 201);
  ASSERT_TRUE(waitFrames(3));
  const JsonReply current = request(port(), "GET", "/api/recordings/current");
  ASSERT_EQ(current.status, 200);
  EXPECT_TRUE(current.body["recording"].get<bool>());
  EXPECT_GE(current.body["frames"].get<int>(), 3);
  EXPECT_GT(current.body["bytes"].get<std::int64_t>(), 0);
  const JsonReply list = request(port(), "GET", "/api/recordings");
  ASSERT_EQ(list.body["recordings"].size(), 1u);
  EXPECT_TRUE(list.body["recordings"][0]["recording"].get<bool>());
  EXPECT_EQ(list.body["current"]["id"], list.body["recordings"][0]["id"]);
  ASSERT_EQ(request(port(), "DELETE", "/api/recordings/current").status, 200);
  EXPECT_EQ(request(port(), "GET", "/api/recordings/current").status, 404);
}

TEST_F(RecordingApi, TheTimeLimitStopsARecording) {
  start([](Config& c) { c.recordings.max_seconds = 0.5; });
  const JsonReply started = request(port(), "POST", "/api/recordings");
  ASSERT_EQ(started.status, 201);
  const JsonReply idle = waitIdle();
  ASSERT_TRUE(idle.body["current"].is_null()) << idle.raw;
  const json last = idle.body["last_finished"];
  EXPECT_EQ(last["id"], started.body["id"]);
  EXPECT_EQ(last["stopped_because"], "max_seconds");
  EXPECT_LE(last["seconds"].get<double>(), 0.5);
  // At least the first frame; how many more depends on how fast this machine ran the loop.
  EXPECT_GE(last["frames"].get<int>(), 1);
  EXPECT_EQ(request(port(), "DELETE", "/api/recordings/current").status, 404);
  const json session =
      json::parse(readText(fs::path(last["folder"].get<std::string>()) / "session.json"));
  EXPECT_EQ(session["summary"]["stopped_because"], "max_seconds");
}

TEST_F(RecordingApi, TheSizeLimitStopsARecording) {
  start();
  const JsonReply started = request(port(), "POST", "/api/recordings", json{{"max_bytes", 400000}});
  ASSERT_EQ(started.status, 201) << started.raw;
  const JsonReply idle = waitIdle();
  const json last = idle.body["last_finished"];
  EXPECT_EQ(last["stopped_because"], "max_bytes");
  EXPECT_LE(last["bytes"].get<std::int64_t>(), 400000);
  EXPECT_LE(folderBytes(last["folder"].get<std::string>()), 400000);
  // A stereo frame of 320x240 is some 50 kB: the limit stopped it after a few, not at once.
  EXPECT_GE(last["frames"].get<int>(), 2);
  EXPECT_GT(last["bytes"].get<std::int64_t>(), 400000 - 120000);
}

TEST_F(RecordingApi, TheDiskLimitRefusesANewRecording) {
  // An older recording takes a third of the room.
  const fs::path old = dir_.path() / "state" / "recordings" / "old";
  fs::create_directories(old);
  writeText(old / "session.json", "{}");
  writeText(old / "left.mjpeg", std::string(100000, 'x'));
  start([](Config& c) {
    c.recordings.max_total_bytes = 300000;
    c.recordings.max_bytes = 300000;
  });
  ASSERT_EQ(request(port(), "POST", "/api/recordings").status, 201);
  const JsonReply idle = waitIdle();
  EXPECT_EQ(idle.body["last_finished"]["stopped_because"], "max_total_bytes") << idle.raw;
  EXPECT_LE(idle.body["total_bytes"].get<std::int64_t>(), 300000);
  const JsonReply refused = request(port(), "POST", "/api/recordings");
  EXPECT_EQ(refused.status, 507) << refused.raw;
  EXPECT_THAT(refused.body["detail"].get<std::string>(), HasSubstr("max_total_bytes"));
  // Deleting the old one makes room again.
  const std::string id = idle.body["last_finished"]["id"];
  const JsonReply deleted = request(port(), "DELETE", "/api/recordings/" + id);
  ASSERT_EQ(deleted.status, 200) << deleted.raw;
  EXPECT_FALSE(fs::exists(idle.body["last_finished"]["folder"].get<std::string>()));
  EXPECT_EQ(request(port(), "GET", "/api/recordings").body["recordings"].size(), 1u)
      << "the old one";
  EXPECT_EQ(request(port(), "POST", "/api/recordings").status, 201);
}

TEST_F(RecordingApi, DeleteAndGetOne) {
  start();
  const JsonReply started = request(port(), "POST", "/api/recordings");
  ASSERT_EQ(started.status, 201);
  const std::string id = started.body["id"];
  EXPECT_EQ(request(port(), "DELETE", "/api/recordings/" + id).status, 409) << "not while it runs";
  ASSERT_EQ(request(port(), "DELETE", "/api/recordings/current").status, 200);
  const JsonReply one = request(port(), "GET", "/api/recordings/" + id);
  ASSERT_EQ(one.status, 200);
  EXPECT_EQ(one.body["id"], id);
  EXPECT_EQ(request(port(), "GET", "/api/recordings/nope").status, 404);
  EXPECT_EQ(request(port(), "DELETE", "/api/recordings/nope").status, 404);
  // Not a way out of the folder.
  fs::create_directories(dir_.path() / "state" / "keep");
  writeText(dir_.path() / "state" / "keep" / "session.json", "{}");
  EXPECT_EQ(request(port(), "DELETE", "/api/recordings/..%2Fkeep").status, 404);
  EXPECT_TRUE(fs::exists(dir_.path() / "state" / "keep" / "session.json"));
  EXPECT_EQ(request(port(), "DELETE", "/api/recordings/" + id).status, 200);
  EXPECT_EQ(request(port(), "GET", "/api/recordings/" + id).status, 404);
}

TEST_F(RecordingApi, BadBodiesAreRefusedNamingTheKey) {
  start();
  JsonReply r = request(port(), "POST", "/api/recordings", json{{"max_seconds", -1}});
  EXPECT_EQ(r.status, 400);
  EXPECT_THAT(r.body["detail"].get<std::string>(), HasSubstr("max_seconds"));
  r = request(port(), "POST", "/api/recordings", json{{"max_bytes", 1e30}});
  EXPECT_EQ(r.status, 400);
  EXPECT_THAT(r.body["detail"].get<std::string>(), HasSubstr("max_bytes"));
  r = request(port(), "POST", "/api/recordings", json{{"duration", 3}});
  EXPECT_EQ(r.status, 400);
  EXPECT_THAT(r.body["detail"].get<std::string>(), HasSubstr("duration: unknown key"));
  r = request(port(), "POST", "/api/recordings", std::optional<std::string>("[1]"));
  EXPECT_EQ(r.status, 400);
  EXPECT_EQ(request(port(), "GET", "/api/recordings").body["recordings"].size(), 0u)
      << "nothing started";
}

TEST_F(RecordingApi, AServerThatStopsEndsItsRecording) {
  start();
  const JsonReply started = request(port(), "POST", "/api/recordings");
  ASSERT_EQ(started.status, 201);
  ASSERT_TRUE(waitFrames(3));
  app_->stop();
  const json session =
      json::parse(readText(fs::path(started.body["folder"].get<std::string>()) / "session.json"));
  EXPECT_EQ(session["summary"]["stopped_because"], "server stopped");
  EXPECT_NO_THROW(rig::Recording::open(started.body["folder"].get<std::string>()));
}

}  // namespace
}  // namespace vergence::testing

// The recordings keys and the "replay:DIR" camera source in the configuration: defaults, the
// refusals naming the key, and a folder that is not a recording refused naming cameras.left.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "unit/recording_test_support.hpp"
#include "vergence/app/rig_factory.hpp"
#include "vergence/config/config_loader.hpp"

namespace vergence::testing {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;
using ::testing::StartsWith;

std::string refusal(const json& document) {
  try {
    const Config config = configFromJson(document);
    app::checkSources(config);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(accepted)";
}

json replay(const std::string& left, const std::string& right) {
  return {{"cameras", {{"left", left}, {"right", right}}}};
}

TEST(ConfigRecordings, DefaultsAndEcho) {
  const Config c = configFromJson(json::object());
  EXPECT_EQ(c.recordingsDir(), "state/recordings");
  EXPECT_EQ(c.recordings.max_bytes, 2LL << 30);
  EXPECT_TRUE(c.recordings.replay_realtime);
  const Config d = configFromJson(json::parse(R"({"state":{"dir":"/var/lib/vergence"},
      "recordings":{"max_seconds":30,"max_bytes":1000000,"max_total_bytes":5000000000,"jpeg_quality":70,
                    "queue_frames":5,"replay_realtime":false,"replay_loop":false}})"));
  EXPECT_EQ(d.recordingsDir(), "/var/lib/vergence/recordings");
  EXPECT_EQ(d.recordings.max_total_bytes, 5000000000LL);
  const json echoed = configToJson(d);
  EXPECT_EQ(echoed["recordings"]["max_total_bytes"], 5000000000LL);
  EXPECT_EQ(echoed["recordings"]["replay_loop"], false);
  EXPECT_EQ(configToJson(configFromJson(echoed)), echoed);
  EXPECT_EQ(configFromJson(json::parse(R"({"recordings":{"dir":"/data/rec"}})")).recordingsDir(),
            "/data/rec");
}

TEST(ConfigRecordings, RefusalsNameTheKey) {
  EXPECT_EQ(refusal(json::parse(R"({"recordings":{"max_bytes":10}})")),
            "recordings.max_bytes: 10 is outside 65536..1125899906842624");
  EXPECT_EQ(refusal(json::parse(R"({"recordings":{"max_bytes":1.5e6}})")),
            "recordings.max_bytes: 1500000.0 is not an integer");
  EXPECT_EQ(
      refusal(json::parse(R"({"recordings":{"max_bytes":100000000,"max_total_bytes":1000000}})")),
      "recordings.max_bytes: 100000000 (max_bytes) is above max_total_bytes 1000000");
  EXPECT_EQ(refusal(json::parse(R"({"recordings":{"max_seconds":0}})")),
            "recordings.max_seconds: 0 is outside 0.01..604800");
  EXPECT_EQ(refusal(json::parse(R"({"recordings":{"jpeg_quality":101}})")),
            "recordings.jpeg_quality: 101 is outside 1..100");
  EXPECT_EQ(refusal(json::parse(R"({"recordings":{"speed":2}})")), "recordings.speed: unknown key");
  EXPECT_EQ(refusal(json::parse(R"({"recordings":{"max_total_bytes":99999999999999999999}})"))
                .rfind("recordings.max_total_bytes: ", 0),
            0u);
}

TEST(ConfigRecordings, ReplayNeedsBothEyesOnOneRecordingAndNoRealMaestro) {
  EXPECT_THAT(refusal(replay("replay:/data/a", "0")),
              StartsWith("cameras.right: one replayed camera"));
  EXPECT_THAT(refusal(replay("0", "replay:/data/a")),
              StartsWith("cameras.left: one replayed camera"));
  EXPECT_THAT(refusal(replay("replay:/data/a", "replay:/data/b")), StartsWith("cameras.right: "));
  EXPECT_THAT(refusal(replay("replay:", "replay:")),
              StartsWith("cameras.left: \"replay:\" needs a recording folder"));
  json document = replay("replay:/data/a", "replay:/data/a");
  document["servos"] = {{"device", "/dev/ttyACM0"}};
  EXPECT_THAT(refusal(document), StartsWith("servos.device: "));
}

TEST(ConfigRecordings, AFolderThatIsNotARecordingIsRefusedNamingCamerasLeft) {
  TempDir dir;
  EXPECT_THAT(
      refusal(replay("replay:" + dir.path().string(), "replay:" + dir.path().string())),
      StartsWith("cameras.left: \"replay:" + dir.path().string() + "\" is not a recording"));
  EXPECT_THAT(refusal(replay("replay:" + dir.path().string(), "replay:" + dir.path().string())),
              HasSubstr("session.json"));
  EXPECT_THAT(refusal(replay("replay:/nonexistent/rec", "replay:/nonexistent/rec")),
              StartsWith("cameras.left: \"replay:/nonexistent/rec\" is not a recording"));
  const std::string folder = writeTestRecording(dir.path(), 3);
  EXPECT_EQ(refusal(replay("replay:" + folder, "replay:" + folder)), "(accepted)");
}

}  // namespace
}  // namespace vergence::testing

// Opening a recording: a good one reads back exactly; every bad one (missing file, truncated,
// a log that does not match the streams, not JSON, no or a future format) is refused with the
// file and the frames.jsonl line named, and nothing is read past a file's end.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>

#include "unit/recording_test_support.hpp"
#include "vergence/rig/recording.hpp"

namespace vergence::testing {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// The message of the RecordingError that opening `folder` throws ("" when it opens).
std::string openError(const std::string& folder) {
  try {
    rig::Recording::open(folder);
  } catch (const rig::RecordingError& e) {
    return e.what();
  }
  return "";
}

class RecordingReader : public ::testing::Test {
 protected:
  void SetUp() override { folder_ = writeTestRecording(dir_.path(), 5); }
  fs::path file(const char* name) const { return fs::path(folder_) / name; }
  std::vector<std::string> log() const { return lines(readText(file("frames.jsonl"))); }
  void setLog(const std::vector<std::string>& l) { writeText(file("frames.jsonl"), joinLines(l)); }
  void editLine(std::size_t index, const std::function<void(nlohmann::json&)>& edit) {
    auto l = log();
    nlohmann::json line = nlohmann::json::parse(l.at(index));
    edit(line);
    l[index] = line.dump();
    setLog(l);
  }
  void editSession(const std::function<void(nlohmann::json&)>& edit) {
    nlohmann::json session = nlohmann::json::parse(readText(file("session.json")));
    edit(session);
    writeText(file("session.json"), session.dump());
  }

  TempDir dir_;
  std::string folder_;
};

TEST_F(RecordingReader, AGoodRecordingReadsBackExactly) {
  const auto recording = rig::Recording::open(folder_);
  ASSERT_EQ(recording->frames().size(), 5u);
  EXPECT_EQ(recording->format(), 1);
  EXPECT_EQ(recording->width(), 64);
  EXPECT_EQ(recording->height(), 48);
  EXPECT_NEAR(recording->durationS(), 4 / 30.0, 1e-9);
  EXPECT_EQ(recording->frames()[3].targets_qus[2], 6003);
  ASSERT_TRUE(recording->frames()[2].faces[0]);
  EXPECT_DOUBLE_EQ(recording->frames()[2].faces[0]->centre.y, 22.25);
  EXPECT_FALSE(recording->frames()[1].faces[0]);
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(*recording->readJpeg(0, i), testJpeg(64, 48, 2 * static_cast<int>(i))) << i;
    EXPECT_EQ(*recording->readJpeg(1, i), testJpeg(64, 48, 2 * static_cast<int>(i) + 1)) << i;
  }
}

// How the recording rig knew each frame's time is kept, and read back; a line without it (an
// older recording) reads as before, and a source nobody knows is named.
TEST_F(RecordingReader, EachEyesTimestampSourceIsKeptAndCheckedWhenThere) {
  editLine(1, [](nlohmann::json& line) {
    line["left"]["timestamp_source"] = "driver";
    line["left"]["timing_uncertainty_s"] = 0.004;
  });
  {
    const auto recording = rig::Recording::open(folder_);
    const rig::RecordedImage& left = recording->frames()[1].eyes[0];
    ASSERT_TRUE(left.timestamp_source);
    EXPECT_EQ(*left.timestamp_source, rig::TimestampSource::Driver);
    EXPECT_DOUBLE_EQ(left.timing_uncertainty_s, 0.004);
    EXPECT_FALSE(recording->frames()[1].eyes[1].timestamp_source);
    EXPECT_FALSE(recording->frames()[0].eyes[0].timestamp_source);
    // Written back as it was read.
    const nlohmann::json again = rig::toJson(recording->frames()[1]);
    EXPECT_EQ(again["left"]["timestamp_source"], "driver");
    EXPECT_FALSE(again["right"].contains("timestamp_source"));
  }
  editLine(2, [](nlohmann::json& line) { line["right"]["timestamp_source"] = "sundial"; });
  const std::string error = openError(folder_);
  EXPECT_THAT(error, HasSubstr("right.timestamp_source"));
  EXPECT_THAT(error, HasSubstr("frames.jsonl"));
}

TEST_F(RecordingReader, NotAFolder) {
  EXPECT_THAT(openError((dir_.path() / "nothing").string()), HasSubstr("nothing: not a folder"));
}

TEST_F(RecordingReader, MissingFilesAreNamed) {
  for (const char* name : {"session.json", "left.mjpeg", "right.mjpeg", "frames.jsonl"}) {
    const fs::path moved = dir_.path() / "moved";
    fs::rename(file(name), moved);
    EXPECT_THAT(openError(folder_), HasSubstr(file(name).string() + ": cannot be opened")) << name;
    fs::rename(moved, file(name));
  }
  EXPECT_EQ(openError(folder_), "");
}

TEST_F(RecordingReader, SessionThatIsNotJson) {
  writeText(file("session.json"), "{\"format\": 1, \"frame_si");
  EXPECT_THAT(openError(folder_), HasSubstr("session.json: not a JSON object"));
}

TEST_F(RecordingReader, MissingFormatVersion) {
  editSession([](nlohmann::json& s) { s.erase("format"); });
  EXPECT_THAT(openError(folder_), HasSubstr("session.json: no \"format\" version"));
}

TEST_F(RecordingReader, FutureFormatVersion) {
  editSession([](nlohmann::json& s) { s["format"] = 2; });
  EXPECT_THAT(openError(folder_),
              HasSubstr("session.json: format 2 is newer than this program reads (1)"));
}

TEST_F(RecordingReader, FormatThatIsNotAVersion) {
  editSession([](nlohmann::json& s) { s["format"] = "one"; });
  EXPECT_THAT(openError(folder_),
              HasSubstr("session.json: \"format\" \"one\" is not a version number"));
}

TEST_F(RecordingReader, TruncatedStreamNamesTheLineAndTheFile) {
  // The right stream cut inside its fourth JPEG: frames.jsonl line 4 points past the end.
  const auto frames = rig::Recording::open(folder_)->frames();
  fs::resize_file(file("right.mjpeg"), frames[3].eyes[1].offset + 10);
  const std::string error = openError(folder_);
  EXPECT_THAT(error, HasSubstr("frames.jsonl line 4: right.mjpeg bytes "));
  EXPECT_THAT(error, HasSubstr("lie past its end (" +
                               std::to_string(frames[3].eyes[1].offset + 10) + " bytes)"));
}

TEST_F(RecordingReader, TruncatedFrameLog) {
  std::string text = readText(file("frames.jsonl"));
  text.resize(text.size() - 20);  // the last line cut short, no newline
  writeText(file("frames.jsonl"), text);
  EXPECT_THAT(openError(folder_), HasSubstr("frames.jsonl line 5: truncated"));
}

TEST_F(RecordingReader, ALineThatIsNotJson) {
  auto l = log();
  l[1] = "{\"frame\": 2, \"left\": ";
  setLog(l);
  EXPECT_THAT(openError(folder_), HasSubstr("frames.jsonl line 2: not JSON"));
}

TEST_F(RecordingReader, ALineWithAFieldMissing) {
  editLine(2, [](nlohmann::json& line) { line.erase("right"); });
  EXPECT_THAT(openError(folder_), HasSubstr("frames.jsonl line 3: no \"right\""));
  editLine(2, [](nlohmann::json& line) {
    line["right"] = {{"t_s", 1.0}, {"offset", -4}, {"length", 9}};
  });
  EXPECT_THAT(openError(folder_),
              HasSubstr("frames.jsonl line 3: \"right.offset\" is not a count"));
}

TEST_F(RecordingReader, AFrameThatIsNotAJpeg) {
  // Line 3's left image moved one byte on: inside a JPEG, not at its start.
  editLine(2, [](nlohmann::json& line) {
    line["left"]["offset"] = line["left"]["offset"].get<int>() + 1;
  });
  EXPECT_THAT(openError(folder_), HasSubstr("frames.jsonl line 3: left.mjpeg bytes at"));
  EXPECT_THAT(openError(folder_), HasSubstr("are not a JPEG"));
}

TEST_F(RecordingReader, ALengthBeyondTheEndIsNotRead) {
  editLine(0, [](nlohmann::json& line) { line["left"]["length"] = 1ULL << 62; });
  EXPECT_THAT(openError(folder_), HasSubstr("frames.jsonl line 1: left.mjpeg bytes 0.."));
  editLine(0, [](nlohmann::json& line) {
    line["left"]["offset"] = 18446744073709551000ULL;  // offset + length would wrap around
    line["left"]["length"] = 1000;
  });
  EXPECT_THAT(openError(folder_), HasSubstr("lie past its end"));
}

TEST_F(RecordingReader, TimeThatRunsBackwards) {
  editLine(3, [](nlohmann::json& line) { line["left"]["t_s"] = 1.0; });
  EXPECT_THAT(openError(folder_), HasSubstr("frames.jsonl line 4: left.t_s goes back in time"));
}

TEST_F(RecordingReader, AnEmptyFrameLog) {
  writeText(file("frames.jsonl"), "");
  EXPECT_THAT(openError(folder_), HasSubstr("frames.jsonl: no frames"));
}

TEST_F(RecordingReader, AnOverlongLine) {
  auto l = log();
  l[0] = std::string(rig::Recording::kMaxLineBytes + 10, ' ');
  setLog(l);
  EXPECT_THAT(openError(folder_), HasSubstr("frames.jsonl line 1: longer than"));
}

TEST_F(RecordingReader, MissingFrameSize) {
  editSession([](nlohmann::json& s) { s.erase("frame_size"); });
  EXPECT_THAT(openError(folder_), HasSubstr("session.json: \"frame_size\" needs"));
}

}  // namespace
}  // namespace vergence::testing

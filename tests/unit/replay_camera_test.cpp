// A recording as the camera pair: the recorded order, bytes and exposure times (moved onto the
// rig's clock), stepped or in real time, looping or ending; a frame that does not decode is
// named and skipped.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "unit/recording_test_support.hpp"
#include "vergence/rig/replay_stereo_camera.hpp"

namespace vergence::testing {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

TEST(ReplayCamera, SteppedPlaysEveryFrameWithTheRecordedTimesAndBytes) {
  TempDir dir;
  const auto recording = rig::Recording::open(writeTestRecording(dir.path(), 5));
  rig::SimulatedClock clock;
  clock.set(100.0);
  rig::ReplayStereoCamera camera(recording, "replay:x", clock, &clock, {false, false});
  EXPECT_EQ(camera.width(), 64);
  EXPECT_EQ(camera.height(), 48);
  for (std::size_t i = 0; i < 5; ++i) {
    const auto pair = camera.next(0.0);
    ASSERT_TRUE(pair) << i;
    EXPECT_EQ(camera.lastIndex(), i);
    // The recorded exposure times, shifted so the first frame is at the clock's start.
    EXPECT_NEAR(pair->left.timestamp_s, 100.0 + i / 30.0, 1e-9);
    EXPECT_NEAR(pair->right.timestamp_s, 100.0 + i / 30.0 + 0.001, 1e-9);
    EXPECT_NEAR(clock.now(), pair->right.timestamp_s, 1e-12)
        << "the stepped clock is at the exposure";
    ASSERT_TRUE(pair->left.encoded);
    EXPECT_EQ(*pair->left.encoded, testJpeg(64, 48, 2 * static_cast<int>(i)));
    EXPECT_EQ(pair->right.image.size(), cv::Size(64, 48));
    EXPECT_LT(
        cv::norm(pair->right.image, testImage(64, 48, 2 * static_cast<int>(i) + 1), cv::NORM_INF),
        60);
    EXPECT_EQ(pair->left.sequence, i + 1);
  }
  EXPECT_FALSE(camera.finished());
  EXPECT_FALSE(camera.next(0.0));
  EXPECT_TRUE(camera.finished());
  EXPECT_FALSE(camera.status().left.ok);
  EXPECT_THAT(camera.status().left.error, HasSubstr("replay ended: all 5 frames played"));
  EXPECT_EQ(camera.status().left.frames, 5u);
}

TEST(ReplayCamera, LoopingStartsAgainWithTimeStillGoingForward) {
  TempDir dir;
  const auto recording = rig::Recording::open(writeTestRecording(dir.path(), 3));
  rig::SimulatedClock clock;
  rig::ReplayStereoCamera camera(recording, "replay:x", clock, &clock, {false, true});
  std::vector<std::size_t> order;
  std::vector<double> times;
  for (int i = 0; i < 7; ++i) {
    const auto pair = camera.next(0.0);
    ASSERT_TRUE(pair);
    order.push_back(*camera.lastIndex());
    times.push_back(pair->left.timestamp_s);
  }
  EXPECT_EQ(order, (std::vector<std::size_t>{0, 1, 2, 0, 1, 2, 0}));
  // The next pass begins one frame interval after the last frame.
  for (std::size_t i = 1; i < times.size(); ++i)
    EXPECT_NEAR(times[i] - times[i - 1], 1 / 30.0, 1e-9) << i;
  EXPECT_FALSE(camera.finished());
}

TEST(ReplayCamera, AFrameThatDoesNotDecodeIsNamedAndSkipped) {
  TempDir dir;
  const std::string folder = writeTestRecording(dir.path(), 4);
  const auto offsets = rig::Recording::open(folder)->frames();
  {
    // Frame 3's left JPEG keeps its start marker, the rest becomes noise.
    std::fstream file(fs::path(folder) / "left.mjpeg",
                      std::ios::in | std::ios::out | std::ios::binary);
    file.seekp(static_cast<std::streamoff>(offsets[2].eyes[0].offset + 3));
    const std::string junk(static_cast<std::size_t>(offsets[2].eyes[0].length - 3), '\x11');
    file.write(junk.data(), static_cast<std::streamsize>(junk.size()));
  }
  const auto recording = rig::Recording::open(folder);
  rig::SimulatedClock clock;
  rig::ReplayStereoCamera camera(recording, "replay:x", clock, &clock, {false, false});
  ASSERT_TRUE(camera.next(0.0));
  ASSERT_TRUE(camera.next(0.0));
  EXPECT_FALSE(camera.next(0.0));
  EXPECT_THAT(camera.status().left.error, HasSubstr("left.mjpeg, frame on frames.jsonl line 3"));
  EXPECT_THAT(camera.firstError(), HasSubstr("frames.jsonl line 3"));
  const auto fourth = camera.next(0.0);
  ASSERT_TRUE(fourth);
  EXPECT_EQ(camera.lastIndex(), 3u);
  EXPECT_TRUE(camera.status().left.ok);
  EXPECT_THAT(camera.firstError(), HasSubstr("frames.jsonl line 3")) << "the first error is kept";
}

TEST(ReplayCamera, RealTimeKeepsTheRecordedSpacingAndALateReaderSkipsAhead) {
  TempDir dir;
  const auto recording = rig::Recording::open(writeTestRecording(dir.path(), 8));
  rig::SteadyClock clock;
  rig::ReplayStereoCamera camera(recording, "replay:x", clock, nullptr, {true, false});
  const auto first = camera.next(1.0);
  ASSERT_TRUE(first);
  const auto second = camera.next(1.0);
  ASSERT_TRUE(second);
  EXPECT_EQ(camera.lastIndex(), 1u);
  EXPECT_NEAR(second->left.timestamp_s - first->left.timestamp_s, 1 / 30.0, 1e-9);
  EXPECT_GE(clock.now(), second->left.timestamp_s) << "not handed out before its time";
  // A reader 120 ms late gets the newest frame that is due, like a live camera's.
  std::this_thread::sleep_for(std::chrono::milliseconds(120));
  const auto late = camera.next(1.0);
  ASSERT_TRUE(late);
  const std::size_t index = *camera.lastIndex();
  EXPECT_GE(index, 4u);  // due by 33 + 120 ms: frame 4 (133 ms) at least
  EXPECT_EQ(camera.status().left.dropped, index - 2);
  EXPECT_NEAR(late->left.timestamp_s - first->left.timestamp_s, index / 30.0, 1e-9);
}

}  // namespace
}  // namespace vergence::testing

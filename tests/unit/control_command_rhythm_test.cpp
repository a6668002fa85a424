// When a pursuit's gaze will be seen: the frame period and the loop's cycle, learnt from the
// frames the controller is handed, and the middle of the frames that see a command.
#include <gtest/gtest.h>

#include "vergence/control/command_rhythm.hpp"

namespace vergence::control {
namespace {

constexpr double kPeriod = 1.0 / 30;

TEST(CommandRhythm, BeforeAnyFramesItAimsAtTheMiddleOfTheFallbackCycle) {
  const CommandRhythm rhythm;
  EXPECT_FALSE(rhythm.framePeriodS());
  EXPECT_FALSE(rhythm.cycleS());
  EXPECT_DOUBLE_EQ(rhythm.aimDelayS(0.010, 0.060), 0.010 + 0.030);
}

TEST(CommandRhythm, LearnsThePeriodFromConsecutiveFramesAndTheCycleFromCommands) {
  CommandRhythm rhythm;
  rhythm.observe(0);
  rhythm.observe(kPeriod);  // held: the next frame came a period later
  rhythm.commanded();
  rhythm.observe(3 * kPeriod);  // one frame skipped while the horns settled
  ASSERT_TRUE(rhythm.framePeriodS());
  EXPECT_NEAR(*rhythm.framePeriodS(), kPeriod, 1e-12);
  ASSERT_TRUE(rhythm.cycleS());
  EXPECT_NEAR(*rhythm.cycleS(), 2 * kPeriod, 1e-12);
}

TEST(CommandRhythm, TheCycleIsARunningMeanOfTheIntervalsAfterCommands) {
  CommandRhythm rhythm;
  rhythm.observe(0);
  rhythm.commanded();
  rhythm.observe(2 * kPeriod);
  rhythm.commanded();
  rhythm.observe(5 * kPeriod);
  const double expected = (1 - CommandRhythm::kCycleWeight) * 2 * kPeriod +
                          CommandRhythm::kCycleWeight * 3 * kPeriod;
  EXPECT_NEAR(*rhythm.cycleS(), expected, 1e-12);
}

// A command sent on a frame exposed at 0 takes effect 2 ms later; the next is sent two frames
// on. The frames that see it are exposed at 1 and 2 periods: aim at 1.5 periods.
TEST(CommandRhythm, AimsAtTheMeanExposureOfTheFramesThatSeeTheGaze) {
  CommandRhythm rhythm;
  rhythm.observe(0);
  rhythm.observe(kPeriod);
  rhythm.commanded();
  rhythm.observe(3 * kPeriod);
  EXPECT_NEAR(rhythm.aimDelayS(0.002, 1.0), 1.5 * kPeriod, 1e-12);
  // A camera 50 ms late: the gaze is first seen by the frame exposed 2 periods on, and the
  // next command, sent 50 ms after the frame 2 periods on, takes effect before the one at 4.
  EXPECT_NEAR(rhythm.aimDelayS(0.052, 1.0), 2.5 * kPeriod, 1e-12);
}

// Frames measured while the horns move: a command every frame, each seen by one frame.
TEST(CommandRhythm, ACommandEveryFrameAimsOneFrameAhead) {
  CommandRhythm rhythm;
  for (int i = 0; i < 5; ++i) {
    rhythm.observe(i * kPeriod);
    rhythm.commanded();
  }
  EXPECT_NEAR(rhythm.aimDelayS(0.002, 1.0), kPeriod, 1e-12);
}

// A fixation's cycle (a decisive move's two halves, each waited out at 0.68 s on a camera whose
// latency is learnt) does not carry over to a pursuit's single moves: it is cut to the longest
// the loop waits for one of those, and a shorter one stays.
TEST(CommandRhythm, ACycleIsLimitedToTheLongestTheNextCommandsWait) {
  CommandRhythm rhythm;
  rhythm.observe(0);
  rhythm.observe(kPeriod);
  rhythm.commanded();
  rhythm.observe(kPeriod + 0.68);
  rhythm.limitCycle(0.1);
  ASSERT_TRUE(rhythm.cycleS());
  EXPECT_NEAR(*rhythm.cycleS(), 0.1, 1e-12);
  rhythm.limitCycle(0.3);
  EXPECT_NEAR(*rhythm.cycleS(), 0.1, 1e-12);
  EXPECT_NEAR(*rhythm.framePeriodS(), kPeriod, 1e-12);
  CommandRhythm unseen;
  unseen.limitCycle(0.1);
  EXPECT_FALSE(unseen.cycleS());
}

// With the frame period known the wait lasts until a frame: 70 ms at 30 frames a second is three
// periods, and a cycle of one frame (frames measured while moving) stays one frame even when the
// move itself would settle within 30 ms.
TEST(CommandRhythm, TheLimitIsRoundedUpToWholeFrames) {
  CommandRhythm rhythm;
  rhythm.observe(0);
  rhythm.observe(kPeriod);
  rhythm.commanded();
  rhythm.observe(kPeriod + 0.68);
  rhythm.limitCycle(0.070);
  EXPECT_NEAR(*rhythm.cycleS(), 3 * kPeriod, 1e-12);
  CommandRhythm every;
  for (int i = 0; i < 5; ++i) {
    every.observe(i * kPeriod);
    every.commanded();
  }
  every.limitCycle(0.030);
  EXPECT_NEAR(*every.cycleS(), kPeriod, 1e-12);
}

TEST(CommandRhythm, ATwiceStampedFrameIsNoPeriodAndResetForgets) {
  CommandRhythm rhythm;
  rhythm.observe(1.0);
  rhythm.observe(1.0);
  EXPECT_FALSE(rhythm.framePeriodS());
  rhythm.observe(1.0 + kPeriod);
  EXPECT_TRUE(rhythm.framePeriodS());
  rhythm.reset();
  EXPECT_FALSE(rhythm.framePeriodS());
  EXPECT_FALSE(rhythm.cycleS());
}

}  // namespace
}  // namespace vergence::control

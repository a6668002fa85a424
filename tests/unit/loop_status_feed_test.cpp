// The loop's status feed: every subscriber gets every status in order; a full queue loses its
// oldest entries and counts them; a dropped subscription is forgotten; close wakes a reader.
#include <gtest/gtest.h>

#include <thread>

#include "vergence/loop/status_feed.hpp"

namespace vergence::loop {
namespace {

StatusFrame frameNumber(std::uint64_t n) {
  StatusFrame f;
  f.status.frame = n;
  f.exposure_s = static_cast<double>(n) / 30.0;
  return f;
}

TEST(LoopStatusFeed, EverySubscriberGetsEveryStatusInOrder) {
  StatusFeed feed;
  EXPECT_FALSE(feed.hasSubscribers());
  auto a = feed.subscribe(8);
  auto b = feed.subscribe(8);
  EXPECT_TRUE(feed.hasSubscribers());
  for (std::uint64_t n = 1; n <= 5; ++n) feed.publish(frameNumber(n));
  for (auto* s : {a.get(), b.get()}) {
    for (std::uint64_t n = 1; n <= 5; ++n) {
      const auto f = s->tryNext();
      ASSERT_TRUE(f);
      EXPECT_EQ(f->status.frame, n);
      EXPECT_DOUBLE_EQ(f->exposure_s, static_cast<double>(n) / 30.0);
    }
    EXPECT_FALSE(s->tryNext());
    EXPECT_EQ(s->dropped(), 0u);
  }
}

TEST(LoopStatusFeed, AFullQueueLosesItsOldestAndCountsThem) {
  StatusFeed feed;
  auto s = feed.subscribe(3);
  for (std::uint64_t n = 1; n <= 7; ++n) feed.publish(frameNumber(n));
  EXPECT_EQ(s->dropped(), 4u);
  for (std::uint64_t n = 5; n <= 7; ++n) EXPECT_EQ(s->tryNext()->status.frame, n);
  EXPECT_FALSE(s->tryNext());
}

TEST(LoopStatusFeed, ADroppedSubscriptionIsForgotten) {
  StatusFeed feed;
  auto s = feed.subscribe(4);
  s.reset();
  EXPECT_FALSE(feed.hasSubscribers());
  feed.publish(frameNumber(1));  // nobody to deliver to, nothing to crash on
}

TEST(LoopStatusFeed, CloseWakesAWaitingReaderForGood) {
  StatusFeed feed;
  auto s = feed.subscribe(4);
  std::optional<StatusFrame> got = frameNumber(99);
  std::thread reader([&] { got = s->next(600.0); });
  s->close();
  reader.join();  // returns at once rather than after ten minutes
  EXPECT_FALSE(got);
  feed.publish(frameNumber(1));
  EXPECT_FALSE(s->tryNext());  // closed: nothing more arrives
}

TEST(LoopStatusFeed, AWaitingReaderGetsWhatIsPublishedFromAnotherThread) {
  StatusFeed feed;
  auto s = feed.subscribe(4);
  std::thread loop([&] { feed.publish(frameNumber(42)); });
  const auto f = s->next(600.0);
  loop.join();
  ASSERT_TRUE(f);
  EXPECT_EQ(f->status.frame, 42u);
}

}  // namespace
}  // namespace vergence::loop

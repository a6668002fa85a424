// The helper thread the face search runs the right eye on: one thread for every job, failures
// handed back to the owner, and nothing left running when it goes.
#include "vergence/rig/helper_thread.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <set>
#include <stdexcept>
#include <thread>

#include <opencv2/imgproc.hpp>

#include "vergence/app/process_memory.hpp"

namespace vergence::rig {
namespace {

TEST(HelperThread, EveryJobRunsOnTheSameThreadThatIsNotTheCallers) {
  HelperThread helper;
  std::set<std::thread::id> ids;
  for (int i = 0; i < 50; ++i) {
    std::thread::id id;
    helper.start([&] { id = std::this_thread::get_id(); });
    helper.wait();
    ids.insert(id);
  }
  ASSERT_EQ(ids.size(), 1u);
  EXPECT_NE(*ids.begin(), std::this_thread::get_id());
}

TEST(HelperThread, RunsBesideTheCallerAndWaitSeesTheResult) {
  HelperThread helper;
  std::atomic<bool> release{false};
  int result = 0;
  helper.start([&] {
    while (!release) std::this_thread::yield();  // only finishes once the caller has gone on
    result = 42;
  });
  release = true;
  helper.wait();
  EXPECT_EQ(result, 42);
}

TEST(HelperThread, AJobsFailureComesBackFromWaitAndTheNextJobStillRuns) {
  HelperThread helper;
  helper.start([] { throw std::runtime_error("right eye: broken"); });
  EXPECT_THROW(
      {
        try {
          helper.wait();
        } catch (const std::runtime_error& e) {
          EXPECT_STREQ(e.what(), "right eye: broken");
          throw;
        }
      },
      std::runtime_error);
  helper.wait();  // the failure was handed over once: nothing left to rethrow
  bool ran = false;
  helper.start([&] { ran = true; });
  helper.wait();
  EXPECT_TRUE(ran);
  helper.start([] { throw std::runtime_error("dropped"); });
  helper.waitQuietly();
  EXPECT_NO_THROW(helper.wait());
}

TEST(HelperThread, OneJobAtATime) {
  HelperThread helper;
  std::atomic<bool> release{false};
  helper.start([&] {
    while (!release) std::this_thread::yield();
  });
  EXPECT_THROW(helper.start([] {}), std::logic_error);
  EXPECT_THROW(helper.start(nullptr), std::invalid_argument);
  release = true;
  helper.wait();
  EXPECT_NO_THROW(helper.start([] {}));
  helper.wait();
}

TEST(HelperThread, GoingAwayWaitsForTheJobStillRunning) {
  std::atomic<bool> finished{false};
  {
    HelperThread helper;
    helper.start([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      finished = true;
    });
  }
  EXPECT_TRUE(finished);
  HelperThread unused;  // and one that never ran anything ends too
}

// Why the helper is a thread of its own and not std::async: OpenCV keeps the thread-local data
// of every thread that ran a parallel_for_ (a grey conversion of a camera frame does) after the
// thread has ended: 845 bytes a thread with std::async, measured. One thread keeps one set.
TEST(HelperThread, OpenCvWorkOnItLeavesNoThreadLocalDataBehind) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer replaces malloc: glibc's arenas, which this reads, are unused";
#endif
  const cv::Mat image(480, 640, CV_8UC3, cv::Scalar(10, 20, 30));
  cv::Mat gray;
  HelperThread helper;
  auto convert = [&] { cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY); };
  for (int i = 0; i < 20; ++i) {
    helper.start(convert);
    helper.wait();
  }
  const std::size_t before = app::readProcessMemory().heap_in_use_bytes;
  constexpr int kJobs = 600;
  for (int i = 0; i < kJobs; ++i) {
    helper.start(convert);
    helper.wait();
  }
  const std::size_t after = app::readProcessMemory().heap_in_use_bytes;
  EXPECT_LT((double(after) - double(before)) / kJobs, 10.0)
      << "heap in use grew " << (double(after) - double(before)) << " bytes over " << kJobs << " jobs";
}

}  // namespace
}  // namespace vergence::rig

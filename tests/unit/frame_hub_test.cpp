// The frame hub: newest frame wins, waiters wake, each option set is encoded once per frame.
#include <atomic>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "vergence/hub/frame_hub.hpp"
#include "vergence/hub/view_renderer.hpp"

namespace vergence::hub {
namespace {

rig::StereoFrame makeFrame(int width, int height, double time_s) {
  rig::StereoFrame frame;
  frame.left.image = cv::Mat(height, width, CV_8UC3, cv::Scalar(40, 80, 120));
  frame.right.image = cv::Mat(height, width, CV_8UC3, cv::Scalar(200, 60, 10));
  frame.left.timestamp_s = frame.right.timestamp_s = time_s;
  return frame;
}

cv::Mat decode(const SharedJpeg& jpeg) {
  return cv::imdecode(cv::Mat(1, static_cast<int>(jpeg->size()), CV_8U, const_cast<std::uint8_t*>(jpeg->data())),
                      cv::IMREAD_COLOR);
}

TEST(FrameHub, EmptyUntilFirstPublish) {
  FrameHub hub;
  EXPECT_EQ(hub.latest(), nullptr);
  EXPECT_EQ(hub.waitNewer(0, 0.01), nullptr);
}

TEST(FrameHub, NewestWinsWithGrowingSequence) {
  FrameHub hub;
  hub.publish(makeFrame(64, 48, 1.0), {});
  hub.publish(makeFrame(64, 48, 2.0), {});
  const auto latest = hub.latest();
  ASSERT_NE(latest, nullptr);
  EXPECT_EQ(latest->sequence(), 2u);
  EXPECT_DOUBLE_EQ(latest->timestampS(View::Left), 2.0);
  EXPECT_EQ(hub.waitNewer(1, 0.01)->sequence(), 2u);
  EXPECT_EQ(hub.waitNewer(2, 0.01), nullptr);
}

TEST(FrameHub, EachViewCarriesItsOwnEyesExposureAndStereoTheLefts) {
  FrameHub hub;
  rig::StereoFrame frame = makeFrame(64, 48, 3.0);
  frame.right.timestamp_s = 3.02;
  hub.publish(frame, {});
  const auto latest = hub.latest();
  EXPECT_DOUBLE_EQ(latest->timestampS(View::Left), 3.0);
  EXPECT_DOUBLE_EQ(latest->timestampS(View::Right), 3.02);
  EXPECT_DOUBLE_EQ(latest->timestampS(View::Stereo), 3.0);
}

TEST(FrameHub, WaiterWakesOnPublish) {
  FrameHub hub;
  std::shared_ptr<const HubFrame> got;
  std::thread waiter([&] { got = hub.waitNewer(0, 30.0); });
  hub.publish(makeFrame(32, 24, 0.5), {});
  waiter.join();
  ASSERT_NE(got, nullptr);
  EXPECT_EQ(got->sequence(), 1u);
}

TEST(FrameHub, CloseReleasesWaiters) {
  FrameHub hub;
  std::shared_ptr<const HubFrame> got = std::make_shared<const HubFrame>(9, makeFrame(8, 8, 0), loop::Annotations{}, nullptr);
  std::thread waiter([&] { got = hub.waitNewer(0, 30.0); });
  hub.close();
  waiter.join();
  EXPECT_EQ(got, nullptr);
  EXPECT_TRUE(hub.closed());
}

TEST(FrameHub, EncodesOncePerOptionSetAcrossThreads) {
  FrameHub hub;
  hub.publish(makeFrame(160, 120, 0), {});
  const auto frame = hub.latest();
  std::vector<SharedJpeg> results(16);
  std::vector<std::thread> readers;
  for (std::size_t i = 0; i < results.size(); ++i) {
    readers.emplace_back([&, i] { results[i] = frame->jpeg({View::Left, 80, 0, false}); });
  }
  for (auto& reader : readers) reader.join();
  for (const auto& result : results) EXPECT_EQ(result.get(), results.front().get());
  EXPECT_EQ(hub.stats().encodes, 1u);
  const auto other = frame->jpeg({View::Left, 50, 0, false});
  EXPECT_NE(other.get(), results.front().get());
  EXPECT_EQ(hub.stats().encodes, 2u);
}

TEST(FrameHub, JpegDecodesToTheAskedView) {
  FrameHub hub;
  hub.publish(makeFrame(160, 120, 0), {});
  const auto frame = hub.latest();
  const cv::Mat left = decode(frame->jpeg({View::Left, 90, 0, false}));
  EXPECT_EQ(left.size(), cv::Size(160, 120));
  EXPECT_NEAR(left.at<cv::Vec3b>(60, 80)[2], 120, 6);
  const cv::Mat right = decode(frame->jpeg({View::Right, 90, 0, false}));
  EXPECT_NEAR(right.at<cv::Vec3b>(60, 80)[0], 200, 6);
  const cv::Mat stereo = decode(frame->jpeg({View::Stereo, 90, 0, false}));
  EXPECT_EQ(stereo.size(), cv::Size(320, 120));
  EXPECT_NEAR(stereo.at<cv::Vec3b>(60, 40)[2], 120, 6);
  EXPECT_NEAR(stereo.at<cv::Vec3b>(60, 280)[0], 200, 6);
  const cv::Mat scaled = decode(frame->jpeg({View::Stereo, 90, 160, false}));
  EXPECT_EQ(scaled.size(), cv::Size(160, 60));
}

TEST(ViewRenderer, OverlayDrawsBoxAndCrossWithoutTouchingTheSource) {
  rig::StereoFrame frame = makeFrame(200, 100, 0);
  const cv::Mat original = frame.left.image.clone();
  loop::Annotations annotations;
  loop::FaceBox face;
  face.box = cv::Rect2d(120, 30, 40, 40);
  face.centre = {140, 50};
  face.tracked = true;
  annotations.faces[0] = face;
  annotations.depth_mm = 612.4;
  const cv::Mat view = renderView(frame, annotations, {View::Left, 90, 0, true});
  EXPECT_EQ(cv::norm(frame.left.image, original, cv::NORM_INF), 0.0);
  EXPECT_NE(view.at<cv::Vec3b>(50, 100), original.at<cv::Vec3b>(50, 100));  // centre cross
  EXPECT_NE(view.at<cv::Vec3b>(30, 140), original.at<cv::Vec3b>(30, 140));  // top of the box
  EXPECT_EQ(view.at<cv::Vec3b>(90, 40), original.at<cv::Vec3b>(90, 40));    // untouched corner
  EXPECT_EQ(renderView(frame, annotations, {View::Right, 90, 0, false}).at<cv::Vec3b>(30, 140),
            frame.right.image.at<cv::Vec3b>(30, 140));  // the right eye has no face and no overlay
}

TEST(ViewRenderer, MissingEyeGivesNoImage) {
  rig::StereoFrame frame = makeFrame(20, 10, 0);
  frame.right.image = cv::Mat();
  EXPECT_TRUE(renderView(frame, {}, {View::Right, 80, 0, false}).empty());
  EXPECT_TRUE(renderView(frame, {}, {View::Stereo, 80, 0, false}).empty());
  EXPECT_FALSE(renderView(frame, {}, {View::Left, 80, 0, false}).empty());
}

TEST(StreamOptions, ViewNamesRoundTrip) {
  for (View view : {View::Left, View::Right, View::Stereo}) EXPECT_EQ(viewFromName(viewName(view)), view);
  EXPECT_FALSE(viewFromName("middle"));
}

}  // namespace
}  // namespace vergence::hub

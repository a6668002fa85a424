// How much of a pursuit's aim ahead the track bears out: all of it on a face that keeps its
// velocity, none on one that turns back within the lead, and none before anything was checked.
#include <gtest/gtest.h>

#include <cmath>

#include "vergence/control/lead_check.hpp"

namespace vergence::control {
namespace {

constexpr double kPeriod = 1.0 / 30;

// Aims `lead_s` ahead from every measurement of the track `at`, extrapolated by the track's
// true velocity `velocity` (a filter that knows the velocity exactly).
template <typename Path, typename Velocity>
LeadCheck checkAlong(Path at, Velocity velocity, double lead_s, double duration_s) {
  LeadCheck check;
  for (int i = 0; i * kPeriod < duration_s; ++i) {
    const double t = i * kPeriod;
    check.measured(t, at(t));
    check.aimed(t, at(t), t + lead_s, velocity(t) * lead_s);
  }
  return check;
}

TEST(LeadCheck, NothingCheckedAimsNoWayAhead) {
  LeadCheck check;
  EXPECT_EQ(check.gain(), cv::Vec3d(0, 0, 0));
  // Aimed, but the track has not yet been measured past the time aimed at.
  check.measured(0, {0, 0, 600});
  check.aimed(0, {0, 0, 600}, 0.3, {30, 0, 0});
  check.measured(0.2, {20, 0, 600});
  EXPECT_EQ(check.checked(), 0);
  EXPECT_EQ(check.gain(), cv::Vec3d(0, 0, 0));
}

TEST(LeadCheck, AFaceKeepingItsVelocityBearsOutTheWholeLead) {
  const cv::Vec3d v(100, -40, 20);
  const LeadCheck check = checkAlong([&](double t) { return cv::Vec3d(0, 0, 600) + v * t; },
                                     [&](double) { return v; }, 0.1, 1.0);
  EXPECT_EQ(check.checked(), LeadCheck::kWindow);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(check.gain()[i], 1.0, 1e-9) << i;
}

// Frames measured 0.6 s apart and aims as far ahead (a camera 150 ms late whose frames are
// measured only at rest) on a sway of 1.2 s: the face is back where it was when the aim comes
// due, and aiming ahead does worse than not at all.
TEST(LeadCheck, AFaceThatTurnsBackWithinTheLeadBearsOutNone) {
  const double omega = 2 * M_PI / 1.2;
  LeadCheck check;
  for (int i = 0; i < 20; ++i) {
    const double t = 0.6 * i + 0.15;
    const cv::Vec3d here(100 * std::sin(omega * t), 0, 600);
    const cv::Vec3d velocity(100 * omega * std::cos(omega * t), 0, 0);
    check.measured(t, here);
    check.aimed(t, here, t + 0.6, velocity * 0.6);
  }
  ASSERT_GT(check.checked(), 0);
  EXPECT_EQ(check.gain()[0], 0.0);
}

// A filter whose velocity is twice the truth (an onset's estimate): half its lead holds.
TEST(LeadCheck, ALeadTwiceTheTravelIsHalved) {
  const cv::Vec3d v(0, 150, 0);
  const LeadCheck check = checkAlong([&](double t) { return cv::Vec3d(0, 0, 600) + v * t; },
                                     [&](double) { return 2 * v; }, 0.2, 2.0);
  EXPECT_NEAR(check.gain()[1], 0.5, 1e-9);
  // An axis the face does not move along has no lead to scale: none is aimed there.
  EXPECT_EQ(check.gain()[0], 0.0);
}

TEST(LeadCheck, ResetForgetsTheChecks) {
  const cv::Vec3d v(100, 0, 0);
  LeadCheck check = checkAlong([&](double t) { return v * t; }, [&](double) { return v; }, 0.1, 1.0);
  ASSERT_GT(check.checked(), 0);
  check.reset();
  EXPECT_EQ(check.checked(), 0);
  EXPECT_EQ(check.gain(), cv::Vec3d(0, 0, 0));
}

}  // namespace
}  // namespace vergence::control

// Pursuit mode: a still face is fixated as geometric mode does; a moving one is tracked by the
// filter and the commands aim ahead of it, pan carrying the conjugate part, the eyes the
// vergence; measurements are taken from where the joints were and weighted by their sigma.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "control_test_support.hpp"
#include "vergence/control/controller_factory.hpp"
#include "vergence/control/geometric_controller.hpp"
#include "vergence/control/pursuit_controller.hpp"

namespace vergence::control {
namespace {

using testing::defaultContext;
using testing::observe;

constexpr double kPeriod = 1.0 / 30;

// A face moving at constant velocity, a frame every period; the head goes where it is sent
// and, as the loop does, skips the frame after each command while the horns settle.
struct MovingFace {
  cv::Vec3d start{0, 0, 600};
  cv::Vec3d velocity{100, 0, 0};
  cv::Vec3d at(double t) const { return start + velocity * t; }
};

struct PursuitRun {
  geometry::HeadAngles angles;
  std::optional<ControlCommand> last;
  double last_exposure_s = 0;
  int commands = 0;
};

PursuitRun follow(PursuitController& controller, const ControlContext& c, const MovingFace& face,
                  double duration_s) {
  PursuitRun run;
  run.angles = *c.head.lookAt(face.at(0));
  for (int frame = 0; frame * kPeriod < duration_s; ++frame) {
    const double t = frame * kPeriod;
    const auto command =
        controller.update(observe(c, run.angles, face.at(t)), HeadState(run.angles, t));
    if (!command) continue;
    run.angles = command->angles;
    run.last = command;
    run.last_exposure_s = t;
    ++run.commands;
    ++frame;  // the frame exposed while the horns settle is not handed over
  }
  return run;
}

TEST(PursuitController, IsAModeTheFactoryMakes) {
  const auto modes = controllerModes();
  EXPECT_NE(std::find(modes.begin(), modes.end(), "pursuit"), modes.end());
  const auto controller = makeController("pursuit", defaultContext());
  ASSERT_TRUE(controller);
  EXPECT_EQ(controller->name(), "pursuit");
}

TEST(PursuitController, AStillFaceIsFixatedAsGeometricModeDoes) {
  const ControlContext c = defaultContext();
  PursuitController pursuit(c);
  GeometricController geometric(c);
  const geometry::HeadAngles start{4, -2, 1.5, 0.5};
  const cv::Vec3d face(30, -20, 500);
  const vision::StereoFaces faces = observe(c, start, face);
  const auto expected = geometric.fixation(faces, HeadState(start, 0));
  const auto command = pursuit.update(faces, HeadState(start, 0));
  ASSERT_TRUE(command && expected);
  EXPECT_FALSE(pursuit.pursuing());
  EXPECT_TRUE(command->fixation);
  EXPECT_EQ(command->policy, expected->policy);
  // A neck the fixation turns must get there (a reversal of just its deadband would be
  // swallowed under HoldIfSmall, with the eyes aimed for it): in both modes.
  ASSERT_NE(command->angles.pan_deg, start.pan_deg);
  EXPECT_EQ(command->policy[static_cast<int>(Joint::Pan)], MovePolicy::Decisive);
  EXPECT_DOUBLE_EQ(command->angles.pan_deg, expected->angles.pan_deg);
  EXPECT_DOUBLE_EQ(command->angles.tilt_deg, expected->angles.tilt_deg);
  EXPECT_DOUBLE_EQ(command->angles.left_deg, expected->angles.left_deg);
  EXPECT_DOUBLE_EQ(command->angles.right_deg, expected->angles.right_deg);
  // Fixated, it holds still.
  EXPECT_FALSE(pursuit.update(observe(c, command->angles, face), HeadState(command->angles, kPeriod)));
}

TEST(PursuitController, AMovingFaceIsTrackedAndTheCommandsAimAheadOfIt) {
  const ControlContext c = defaultContext();
  PursuitController pursuit(c);
  const MovingFace face;
  const PursuitRun run = follow(pursuit, c, face, 2.0);
  EXPECT_TRUE(pursuit.pursuing());
  ASSERT_TRUE(run.last);
  EXPECT_EQ(run.last->reason, "pursue");
  EXPECT_NEAR(pursuit.filter().velocity()[0], 100, 5);
  EXPECT_NEAR(pursuit.filter().velocity()[2], 0, 5);
  // The command sent on a frame is seen by the next two (one skipped, then the next
  // command's): the head turns to the face 1.5 periods on, not to where the frame saw it.
  const double ahead = c.head.lookAt(face.at(run.last_exposure_s + 1.5 * kPeriod))->pan_deg;
  const double seen = c.head.lookAt(face.at(run.last_exposure_s))->pan_deg;
  EXPECT_NEAR(run.last->angles.pan_deg, ahead, 0.05);
  EXPECT_GT(run.last->angles.pan_deg - seen, 0.3);  // 5 mm at 600 mm
  // A command every other frame: the loop's cycle, no more.
  EXPECT_LE(run.commands, static_cast<int>(2.0 / kPeriod / 2) + 1);
}

// Hering's law: the head turns to the face, the eyes converge symmetrically about it.
TEST(PursuitController, PanCarriesTheConjugatePartAndTheEyesTheVergence) {
  const ControlContext c = defaultContext();
  PursuitController pursuit(c);
  MovingFace face;
  face.start = {-150, 0, 600};
  face.velocity = {150, 0, 0};
  const PursuitRun run = follow(pursuit, c, face, 2.0);
  ASSERT_TRUE(run.last);
  EXPECT_GT(run.angles.pan_deg, 10);  // the face is 150 mm right of centre by now
  // Symmetric within what is not worth an eye's move (a pixel, 0.14 degrees here).
  EXPECT_NEAR(run.angles.left_deg, run.angles.right_deg, 0.3);
}

TEST(PursuitController, TheFaceIsSeenFromWhereTheJointsWereAtTheExposure) {
  const ControlContext c = defaultContext();
  PursuitController pursuit(c);
  const cv::Vec3d face(40, 10, 700);
  const geometry::HeadAngles then{5, 1, 3, 4};
  HeadState head(geometry::HeadAngles{9, -1, 2, 2}, 1.0);  // commanded since
  head.exposure_s = 0.95;
  head.exposure_angles = then;
  head.moving = true;
  const auto seen = pursuit.measure(observe(c, then, face), head);
  ASSERT_TRUE(seen);
  EXPECT_LT(cv::norm(seen->point_mm - face), 1e-6);
}

TEST(PursuitController, AFrameTakenWhileMovingWeighsLess) {
  const ControlContext c = defaultContext();
  PursuitController pursuit(c);
  const cv::Vec3d face(0, 0, 600);
  const geometry::HeadAngles a = *c.head.lookAt(face);
  HeadState rest(a, 0);
  HeadState moving = rest;
  moving.moving = true;
  moving.exposure_sigma_deg = {0.3, 0.1, 0.3, 0.3};
  const auto still = pursuit.measure(observe(c, a, face), rest);
  const auto blurred = pursuit.measure(observe(c, a, face), moving);
  ASSERT_TRUE(still && blurred);
  for (int i = 0; i < 3; ++i) EXPECT_GT(blurred->covariance(i, i), 4 * still->covariance(i, i)) << i;
}

TEST(PursuitController, ResetForgetsTheTrack) {
  const ControlContext c = defaultContext();
  PursuitController pursuit(c);
  follow(pursuit, c, MovingFace{}, 1.0);
  ASSERT_TRUE(pursuit.pursuing());
  pursuit.reset();
  EXPECT_FALSE(pursuit.pursuing());
  EXPECT_FALSE(pursuit.filter().initialised());
}

TEST(PursuitController, ATrackNotSeenForAWhileIsForgotten) {
  const ControlContext c = defaultContext();
  PursuitController pursuit(c);
  const PursuitRun run = follow(pursuit, c, MovingFace{}, 1.0);
  ASSERT_TRUE(pursuit.pursuing());
  const double later = 1.0 + PursuitController::kForgetAfterS + 0.1;
  pursuit.update(vision::StereoFaces{}, HeadState(run.angles, later));
  EXPECT_FALSE(pursuit.filter().initialised());
  EXPECT_FALSE(pursuit.pursuing());
}

// A camera whose latency is learnt hands over one frame in 0.57 s at 150 ms (only frames at rest
// are measured): the frames between are not frames without the face, and the track must live
// through them. Forgotten on the gap, it restarted on every frame and never had a velocity.
TEST(PursuitController, ATrackMeasuredFarApartIsKeptAndPursued) {
  const ControlContext c = defaultContext();
  PursuitController pursuit(c);
  const MovingFace face{};
  const double gap = PursuitController::kForgetAfterS + 0.1;
  geometry::HeadAngles angles = *c.head.lookAt(face.at(0));
  for (int i = 0; i < 8; ++i) {
    const double t = i * gap;
    if (const auto command = pursuit.update(observe(c, angles, face.at(t)), HeadState(angles, t))) {
      angles = command->angles;
    }
  }
  EXPECT_TRUE(pursuit.pursuing());
  EXPECT_NEAR(pursuit.filter().velocity()[0], face.velocity[0], 20.0);
  // A frame without the face that long after the last that showed it still forgets the track.
  pursuit.update(vision::StereoFaces{}, HeadState(angles, 8 * gap));
  EXPECT_FALSE(pursuit.filter().initialised());
}

// A wild centre (a detector's garbage, a division by zero upstream) must not poison the
// track: every later command would be NaN.
TEST(PursuitController, NonsenseFacesNeverPoisonTheTrack) {
  const ControlContext c = defaultContext();
  PursuitController pursuit(c);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const geometry::HeadAngles a{};
  double t = 0;
  for (const cv::Point2d p : {cv::Point2d(nan, 10), cv::Point2d(inf, -inf), cv::Point2d(1e12, 3),
                              cv::Point2d(-5e9, 2e9)}) {
    vision::StereoFaces faces;
    for (auto& eye : faces.eyes) {
      vision::FaceMeasurement f;
      f.centre = p;
      f.box = cv::Rect2d(0, 0, 40, 40);
      eye = f;
    }
    pursuit.update(faces, HeadState(a, t += kPeriod));
    if (pursuit.filter().initialised()) {
      const cv::Vec3d x = pursuit.filter().position();
      EXPECT_TRUE(std::isfinite(x[0]) && std::isfinite(x[1]) && std::isfinite(x[2]));
    }
  }
  // A real face afterwards is tracked as ever.
  const PursuitRun run = follow(pursuit, c, MovingFace{}, 1.5);
  EXPECT_TRUE(pursuit.pursuing());
  ASSERT_TRUE(run.last);
  EXPECT_TRUE(std::isfinite(run.last->angles.pan_deg));
}

}  // namespace
}  // namespace vergence::control

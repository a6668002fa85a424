// Acquisition: along one eye's ray when it alone sees the face, a sweep when neither does.
#include <gtest/gtest.h>

#include "control_test_support.hpp"
#include "vergence/control/acquisition.hpp"

namespace vergence::control {
namespace {

using testing::defaultContext;
using testing::observe;
using testing::projectInto;

TEST(Acquisition, OneEyeLooksAlongItsRayAtTheDepthTheFaceSizeSuggests) {
  const ControlContext c = defaultContext(250);
  Acquisition acquisition(c);
  const cv::Vec3d p(0, 0, 300);
  const geometry::HeadAngles start{0, 0, 2, 2};
  // A 150 mm face at 300 mm is fx * 150 / 300 px wide.
  const double box = c.camera(geometry::Eye::Left).fx() * 150 / 300;
  vision::StereoFaces faces = observe(c, start, p, box);
  faces.eyes[1].reset();  // the right eye does not see it
  ASSERT_TRUE(faces.eyes[0]);
  EXPECT_FALSE(acquisition.update(faces, {start, 0, std::nullopt}));  // one frame is a flicker
  const auto command = acquisition.update(faces, {start, 0, std::nullopt});
  ASSERT_TRUE(command);
  // The first guess is the right depth: both eyes end up on the face.
  for (geometry::Eye eye : {geometry::Eye::Left, geometry::Eye::Right}) {
    const auto pixel = projectInto(c, command->angles, eye, p);
    ASSERT_TRUE(pixel);
    EXPECT_NEAR(pixel->x, c.camera(geometry::Eye::Left).cx(), 1.0);
  }
}

TEST(Acquisition, LaterGuessesTryOtherDepths) {
  const ControlContext c = defaultContext();
  Acquisition acquisition(c);
  vision::FaceMeasurement face;
  face.box = {300, 200, 100, 100};
  const auto depths = acquisition.rayDepths(geometry::Eye::Left, face, 800.0);
  ASSERT_GE(depths.size(), 4u);
  EXPECT_NEAR(depths[0], c.camera(geometry::Eye::Left).fx() * 1.5, 1e-9);
  EXPECT_DOUBLE_EQ(depths[1], 800.0);
}

TEST(Acquisition, NeitherEyeSweepsAfterTheGraceFrames) {
  const ControlContext c = defaultContext();
  Acquisition acquisition(c);
  const vision::StereoFaces none;
  for (int i = 1; i < c.control.lost_after_frames; ++i) {
    EXPECT_FALSE(acquisition.update(none, {{}, 0, std::nullopt}));
  }
  std::vector<geometry::HeadAngles> poses;
  for (std::size_t i = 0; i < Acquisition::sweepPattern().size(); ++i) {
    const auto command = acquisition.update(none, {{}, 0, std::nullopt});
    ASSERT_TRUE(command);
    EXPECT_EQ(command->reason, "sweep");
    poses.push_back(command->angles);
  }
  // The sweep covers near vergence (15 cm) and both sides.
  double most_vergence = 0, most_left = 0, most_right = 0;
  for (const auto& a : poses) {
    most_vergence = std::max(most_vergence, a.left_deg);
    most_left = std::min(most_left, a.pan_deg);
    most_right = std::max(most_right, a.pan_deg);
  }
  EXPECT_NEAR(most_vergence, std::atan2(50, 150) * 180 / M_PI, 0.1);
  EXPECT_LT(most_left, -20);
  EXPECT_GT(most_right, 20);
  EXPECT_TRUE(acquisition.sweeping());
  acquisition.found();
  EXPECT_FALSE(acquisition.sweeping());
}

}  // namespace
}  // namespace vergence::control

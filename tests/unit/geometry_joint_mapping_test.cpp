// Servo position <-> angle in floating point, equations 3.1 and 3.3.
#include <cmath>

#include <gtest/gtest.h>

#include "vergence/config/config.hpp"
#include "vergence/geometry/joint_mapping.hpp"

using namespace vergence;
using namespace vergence::geometry;

TEST(JointMapping, Equation33GivesTheSeedsScale) {
  EXPECT_DOUBLE_EQ(qusPerDegree(992 * 4, 2000 * 4, 90.0), 44.8);
}

TEST(JointMapping, Equation31FovFromAWall) {
  // Half the visible wall equal to the distance is a 90 degree FoV.
  EXPECT_NEAR(fovFromWall(1000, 1000), 90.0, 1e-12);
  // The seed's camera: about 75 degrees, e.g. 767 mm half-width at 1000 mm.
  EXPECT_NEAR(fovFromWall(1000 * std::tan(37.5 * M_PI / 180), 1000), 75.0, 1e-9);
}

TEST(JointMapping, AngleAndPositionRoundTripWithoutTruncation) {
  JointConfig j;  // neutral 5984, 44.8 qus per degree
  j.direction = -1;
  // The seed's (int) angle * 44.8 turned 0.9 degrees into nothing; here it is 40.32 qus.
  EXPECT_NEAR(angleToPosition(j, 0.9), 5984 - 40.32, 1e-9);
  EXPECT_EQ(angleToClampedPosition(j, 0.9), 5944);
  for (double angle = -40; angle <= 40; angle += 0.37) {
    EXPECT_NEAR(positionToAngle(j, angleToPosition(j, angle)), angle, 1e-12);
  }
}

TEST(JointMapping, ContractSignConvention) {
  JointConfig j;
  j.direction = 1;
  EXPECT_DOUBLE_EQ(positionToAngle(j, 5984 + 448), 10.0);
  j.direction = -1;
  EXPECT_DOUBLE_EQ(positionToAngle(j, 5984 + 448), -10.0);
}

TEST(JointMapping, ClampingNeverLeavesTheLimits) {
  JointConfig j;
  bool at_limit = false;
  EXPECT_EQ(angleToClampedPosition(j, 1000, &at_limit), j.max_qus);
  EXPECT_TRUE(at_limit);
  EXPECT_EQ(angleToClampedPosition(j, -1000, &at_limit), j.min_qus);
  EXPECT_TRUE(at_limit);
  EXPECT_EQ(angleToClampedPosition(j, 1.0, &at_limit), 5984 + 45);
  EXPECT_FALSE(at_limit);
  EXPECT_EQ(clampPosition(j, std::nan(""), &at_limit), j.neutral_qus);
  EXPECT_TRUE(at_limit);
  const AngleRange range = angleRange(j);
  EXPECT_NEAR(range.low_deg, -45.0, 1e-9);
  EXPECT_NEAR(range.high_deg, 45.0, 1e-9);
}

// The fuzzy pieces of the Kyriakoulis and Gasteratos controller: membership functions, sum
// aggregation, centroid defuzzification, and the rule base of the seed's table 2.1.
#include <gtest/gtest.h>

#include <cmath>

#include "vergence/control/fuzzy_sets.hpp"
#include "vergence/control/fuzzy_vergence_rules.hpp"

namespace vergence::control::fuzzy {
namespace {

TEST(FuzzySets, GaussianIsOneAtItsCentreAndFallsAsTheNormalCurve) {
  const GaussianSet set{0.6, 0.1};
  EXPECT_DOUBLE_EQ(set.degree(0.6), 1.0);
  EXPECT_NEAR(set.degree(0.7), std::exp(-0.5), 1e-12);
  EXPECT_NEAR(set.degree(0.5), std::exp(-0.5), 1e-12);
  EXPECT_NEAR(set.degree(0.8), std::exp(-2.0), 1e-12);
  EXPECT_LT(set.degree(1.2), 1e-7);
}

TEST(FuzzySets, AnOpenGaussianIsOneBeyondItsCentre) {
  const GaussianSet above{0.9, 0.05, GaussianSet::Open::Above};
  EXPECT_DOUBLE_EQ(above.degree(0.95), 1.0);
  EXPECT_DOUBLE_EQ(above.degree(1.0), 1.0);
  EXPECT_NEAR(above.degree(0.85), std::exp(-0.5), 1e-12);
  const GaussianSet below{0.1, 0.2, GaussianSet::Open::Below};
  EXPECT_DOUBLE_EQ(below.degree(-1.0), 1.0);
  EXPECT_NEAR(below.degree(0.3), std::exp(-0.5), 1e-12);
}

TEST(FuzzySets, TrapezoidRisesIsFlatAndFalls) {
  const TrapezoidSet set{0, 2, 4, 8};
  EXPECT_DOUBLE_EQ(set.degree(-0.1), 0.0);
  EXPECT_DOUBLE_EQ(set.degree(0), 0.0);
  EXPECT_DOUBLE_EQ(set.degree(1), 0.5);
  EXPECT_DOUBLE_EQ(set.degree(2), 1.0);
  EXPECT_DOUBLE_EQ(set.degree(3), 1.0);
  EXPECT_DOUBLE_EQ(set.degree(4), 1.0);
  EXPECT_DOUBLE_EQ(set.degree(6), 0.5);
  EXPECT_DOUBLE_EQ(set.degree(8), 0.0);
  EXPECT_DOUBLE_EQ(set.degree(9), 0.0);
  // A vertical edge (a == b): 1 from there on.
  const TrapezoidSet edge{0, 0, 0, 3};
  EXPECT_DOUBLE_EQ(edge.degree(0), 1.0);
  EXPECT_NEAR(edge.degree(1), 2.0 / 3.0, 1e-12);
}

TEST(FuzzySets, SumAggregationAddsTheClippedSetsAndMayExceedOne) {
  const std::vector<FiredSet> fired{{{0, 1, 3, 4}, 0.5}, {{2, 3, 5, 6}, 0.8}};
  EXPECT_DOUBLE_EQ(aggregateSum(fired, 0.5), 0.5);        // the first's slope, under its clip
  EXPECT_DOUBLE_EQ(aggregateSum(fired, 3.0), 0.5 + 0.8);  // both tops: the sum, not the max
  EXPECT_DOUBLE_EQ(aggregateSum(fired, 5.5), 0.5);        // the second's slope
  EXPECT_DOUBLE_EQ(aggregateSum(fired, 7.0), 0.0);
}

TEST(FuzzySets, CentroidOfASymmetricSetIsItsMiddleAtAnyClip) {
  for (double truth : {1.0, 0.5, 0.1}) {
    double area = 0;
    EXPECT_NEAR(centroid({{{-1, 0, 2, 3}, truth}}, -10, 10, 4000, &area), 1.0, 1e-6) << truth;
    EXPECT_GT(area, 0);
  }
}

TEST(FuzzySets, CentroidOfARightTriangleIsAThirdOfItsBase) {
  EXPECT_NEAR(centroid({{{0, 0, 0, 3}, 1.0}}, -10, 10, 20000), 1.0, 1e-3);
}

TEST(FuzzySets, CentroidWeighsTheSetsByTheirClippedAreas) {
  // Two equal triangles at -4 and +2: with equal truth halfway; with truths 1 and 0.5 the
  // clipped areas are 1 and 0.75 (a triangle of base 2 clipped at 0.5 keeps three quarters).
  const TrapezoidSet left{-5, -4, -4, -3}, right{1, 2, 2, 3};
  EXPECT_NEAR(centroid({{left, 1.0}, {right, 1.0}}, -10, 10, 20000), -1.0, 1e-6);
  EXPECT_NEAR(centroid({{left, 1.0}, {right, 0.5}}, -10, 10, 20000),
              (-4 * 1.0 + 2 * 0.75) / 1.75, 1e-4);
}

TEST(FuzzySets, NothingFiredHasNoAreaAndNoStep) {
  double area = 1;
  EXPECT_DOUBLE_EQ(centroid({{{0, 1, 2, 3}, 0.0}}, -10, 10, 1000, &area), 0.0);
  EXPECT_DOUBLE_EQ(area, 0.0);
}

TEST(FuzzyVergenceRules, TableTwoPointOneAsTheSeedGivesIt) {
  using D = Distance;
  using S = Similarity;
  EXPECT_EQ(rule(D::VeryNear, S::VeryLow), Step::DivergeMuch);
  EXPECT_EQ(rule(D::VeryNear, S::High), Step::Diverge);
  EXPECT_EQ(rule(D::Near, S::Low), Step::Diverge);
  EXPECT_EQ(rule(D::Average, S::VeryLow), Step::DivergeMuch);
  EXPECT_EQ(rule(D::Average, S::High), Step::Zero);
  EXPECT_EQ(rule(D::Far, S::VeryLow), Step::VergeMuch);
  EXPECT_EQ(rule(D::Far, S::High), Step::Verge);
  EXPECT_EQ(rule(D::VeryFar, S::Low), Step::VergeMuch);
  EXPECT_EQ(rule(D::VeryFar, S::Average), Step::Verge);
  // "Very high" similarity: no vergence at any depth.
  for (int d = 0; d < 5; ++d) EXPECT_EQ(rule(static_cast<D>(d), S::VeryHigh), Step::Zero) << d;
}

TEST(FuzzyVergenceRules, EveryInputFiresSomeRule) {
  for (double zncc : {-1.0, 0.0, 0.5, 1.0}) {
    for (double depth : {50.0, 600.0, 1e6}) {
      double total = 0;
      for (const FiredSet& f : fireRules(zncc, depth)) total += f.truth;
      EXPECT_GT(total, 0.5) << zncc << " " << depth;
    }
  }
}

TEST(FuzzyVergenceRules, DissimilarWindowsStepMuchTheWayTheDepthRowSays) {
  EXPECT_LT(vergenceStepDeg(0.0, 150), -5.0);  // very near, very low: diverge much
  EXPECT_GT(vergenceStepDeg(0.0, 3000), 5.0);  // very far, very low: verge much
  EXPECT_LT(vergenceStepDeg(0.4, 400), -0.8);  // near, low: diverge
  EXPECT_GT(vergenceStepDeg(0.55, 1000), 0.8); // far, average: verge
}

// Not monotonic in between: where two rows overlap they may disagree (at 60 cm "average,
// average" diverges while "far, high" verges), and the sum lets them cancel in part.
TEST(FuzzyVergenceRules, TheStepShrinksToAlmostNothingAsTheWindowsBecomeAlike) {
  for (double depth : {150.0, 350.0, 600.0, 1000.0, 3000.0}) {
    EXPECT_GT(std::abs(vergenceStepDeg(0.0, depth)), 3.0) << depth;
    EXPECT_GT(std::abs(vergenceStepDeg(0.2, depth)), 4 * std::abs(vergenceStepDeg(0.95, depth)))
        << depth;
    // The "high" sets' tails leave a tenth of a degree: under a pixel of disparity.
    EXPECT_LT(std::abs(vergenceStepDeg(0.99, depth)), 0.15) << depth;
  }
}

TEST(FuzzyVergenceRules, TheFoldedSizeAddsWhatTheSignedStepCancels) {
  // Where the rows agree (very far: every rule verges or holds) the size is the step itself.
  EXPECT_NEAR(vergenceStepSizeDeg(0.3, 3000), vergenceStepDeg(0.3, 3000), 1e-9);
  // Mirrored output sets: a rule's moment keeps its size, so the folded centroid is never
  // smaller than the signed one's size, and where average and far overlap it is much larger.
  for (double zncc : {0.0, 0.3, 0.55, 0.75, 0.9}) {
    for (double depth : {150.0, 350.0, 500.0, 800.0, 1500.0}) {
      EXPECT_GE(vergenceStepSizeDeg(zncc, depth), std::abs(vergenceStepDeg(zncc, depth)) - 1e-9)
          << zncc << " " << depth;
    }
  }
  EXPECT_LT(std::abs(vergenceStepDeg(0.73, 550)), 0.5);
  EXPECT_GT(vergenceStepSizeDeg(0.73, 550), 0.8);
}

}  // namespace
}  // namespace vergence::control::fuzzy

// Table 2.1 and its sets; inference by min, sum and centroid.
#include "vergence/control/fuzzy_vergence_rules.hpp"

#include <algorithm>

namespace vergence::control::fuzzy {

namespace {

using Open = GaussianSet::Open;

Step sizeOf(Step step) {
  if (step == Step::DivergeMuch) return Step::VergeMuch;
  if (step == Step::Diverge) return Step::Verge;
  return step;
}

}  // namespace

const std::array<GaussianSet, 5>& similaritySets() {
  // Tight at the top: the difference between a matched window (0.95) and one a pixel or two
  // off (0.85-0.9) is where the step must shrink to nothing.
  static const std::array<GaussianSet, 5> sets{{{0.10, 0.15, Open::Below},
                                                {0.35, 0.10, Open::None},
                                                {0.55, 0.10, Open::None},
                                                {0.75, 0.08, Open::None},
                                                {0.93, 0.05, Open::Above}}};
  return sets;
}

const std::array<GaussianSet, 5>& distanceSets() {
  // Wider with distance: vergence changes little beyond a metre.
  static const std::array<GaussianSet, 5> sets{{{200, 80, Open::Below},
                                                {350, 100, Open::None},
                                                {600, 150, Open::None},
                                                {1000, 250, Open::None},
                                                {1800, 500, Open::Above}}};
  return sets;
}

const std::array<TrapezoidSet, 5>& stepSets() {
  // From parallel eyes a face at 30 cm needs 19 degrees of vergence (100 mm baseline): "much"
  // is several degrees, a plain step one or two, zero a few servo quanta either way.
  static const std::array<TrapezoidSet, 5> sets{{{-12, -10, -6, -3},
                                                 {-4, -2, -1, 0},
                                                 {-0.6, -0.2, 0.2, 0.6},
                                                 {0, 1, 2, 4},
                                                 {3, 6, 10, 12}}};
  return sets;
}

Step rule(Distance distance, Similarity similarity) {
  using S = Step;
  // Rows: very near .. very far; columns: very low .. very high ZNCC (the seed's table 2.1).
  static const S table[5][5] = {
      {S::DivergeMuch, S::DivergeMuch, S::Diverge, S::Diverge, S::Zero},
      {S::DivergeMuch, S::Diverge, S::Diverge, S::Diverge, S::Zero},
      {S::DivergeMuch, S::Diverge, S::Diverge, S::Zero, S::Zero},
      {S::VergeMuch, S::Verge, S::Verge, S::Verge, S::Zero},
      {S::VergeMuch, S::VergeMuch, S::Verge, S::Verge, S::Zero},
  };
  return table[static_cast<int>(distance)][static_cast<int>(similarity)];
}

std::vector<FiredSet> fireRules(double zncc, double gaze_depth_mm, bool folded) {
  std::vector<FiredSet> fired;
  fired.reserve(25);
  for (int d = 0; d < 5; ++d) {
    const double distance = distanceSets()[d].degree(gaze_depth_mm);
    for (int s = 0; s < 5; ++s) {
      const double truth = std::min(distance, similaritySets()[s].degree(zncc));
      Step step = rule(static_cast<Distance>(d), static_cast<Similarity>(s));
      if (folded) step = sizeOf(step);
      fired.push_back({stepSets()[static_cast<int>(step)], truth});
    }
  }
  return fired;
}

double vergenceStepDeg(double zncc, double gaze_depth_mm) {
  return centroid(fireRules(zncc, gaze_depth_mm), -kStepUniverseDeg, kStepUniverseDeg);
}

double vergenceStepSizeDeg(double zncc, double gaze_depth_mm) {
  return centroid(fireRules(zncc, gaze_depth_mm, true), -kStepUniverseDeg, kStepUniverseDeg);
}

}  // namespace vergence::control::fuzzy

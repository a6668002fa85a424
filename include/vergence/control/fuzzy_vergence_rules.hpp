// The Kyriakoulis and Gasteratos rule base (the seed's table 2.1) with its input and output
// sets: the similarity of the eyes' central windows (ZNCC) and the depth of the point of gaze
// in, a vergence step out. The seed's figures 2.6-2.8 did not survive in its text, so the sets'
// centres and widths are ours, chosen for this head's range (15 cm to the room's 3.5 m) and
// for the ZNCC a face window reaches on the simulated and real cameras (about 0.95 matched).
#pragma once

#include <array>
#include <vector>

#include "vergence/control/fuzzy_sets.hpp"

namespace vergence::control::fuzzy {

enum class Similarity { VeryLow, Low, Average, High, VeryHigh };
enum class Distance { VeryNear, Near, Average, Far, VeryFar };
enum class Step { DivergeMuch, Diverge, Zero, Verge, VergeMuch };

// Inputs: ZNCC (-1..1) and the depth of the point of gaze, the seed's equation 2.2 (mm).
const std::array<GaussianSet, 5>& similaritySets();
const std::array<GaussianSet, 5>& distanceSets();
// Output: the change of the total vergence angle (left + right), degrees, positive verging.
const std::array<TrapezoidSet, 5>& stepSets();
inline constexpr double kStepUniverseDeg = 12.0;  // the output is defined on +-12 degrees

// Table 2.1: the step for a distance (row) and a similarity (column).
Step rule(Distance distance, Similarity similarity);

// Every rule fired with the minimum of its two input degrees (25 rules, some with 0 truth).
// `folded`: each rule's output taken by its size only (diverge much as verge much, diverge as
// verge), for a caller that knows the direction from elsewhere.
std::vector<FiredSet> fireRules(double zncc, double gaze_depth_mm, bool folded = false);

// The defuzzified step (degrees of total vergence, positive verging): the centroid of the
// summed, clipped output sets, as the published controller has it.
double vergenceStepDeg(double zncc, double gaze_depth_mm);
// Its size alone, from the folded rules (0 or more). Where two rows overlap and disagree in
// direction ("average, average" diverges, "far, high" verges) the signed centroid cancels them
// out; a caller that takes the direction from the images wants their sizes to add up instead.
double vergenceStepSizeDeg(double zncc, double gaze_depth_mm);

}  // namespace vergence::control::fuzzy

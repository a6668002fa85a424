// The fuzzy-logic pieces of the Kyriakoulis and Gasteratos vergence controller (the seed's
// section 2.2.4): Gaussian input sets, trapezoidal output sets, rules fired with the minimum
// of their inputs, the clipped output sets summed ("sum" aggregation) and the centroid of the
// sum (the centre of the area under it). Pure, and small enough to test number for number.
#pragma once

#include <vector>

namespace vergence::control::fuzzy {

// A Gaussian membership function. The outermost sets of an input are open towards the outside
// (1 beyond their centre), so that every input value belongs to some set: a ZNCC of -0.5 is
// "very low", not nothing.
struct GaussianSet {
  enum class Open { None, Below, Above };
  double centre = 0;
  double sigma = 1;
  Open open = Open::None;
  double degree(double x) const;
};

// A trapezoid: 0 up to `a`, rising to 1 at `b`, 1 to `c`, falling to 0 at `d` (a <= b <= c <= d).
struct TrapezoidSet {
  double a = 0, b = 0, c = 0, d = 0;
  double degree(double x) const;
};

// One output set clipped at the truth of the rules that fire it (Mamdani implication).
struct FiredSet {
  TrapezoidSet set;
  double truth = 0;
};

// The sum of the clipped sets at x: the seed's "sum" aggregation (it may exceed 1 where sets
// overlap, which is what distinguishes it from "max").
double aggregateSum(const std::vector<FiredSet>& fired, double x);

// The centroid of the aggregated output over [lo, hi], sampled at `samples` points (the
// midpoint rule); 0, with `*area` = 0, when nothing fired.
double centroid(const std::vector<FiredSet>& fired, double lo, double hi, int samples = 2000,
                double* area = nullptr);

}  // namespace vergence::control::fuzzy

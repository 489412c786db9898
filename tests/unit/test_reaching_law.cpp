// Eq.(12): the reaching law opposes s, is odd, and grows monotonically with |s|.
#include <gtest/gtest.h>

#include <cmath>

#include "qc/core/reaching_law.hpp"

TEST(ReachingLaw, OpposesSAndIsOdd) {
  const qc::ReachingLawParams<double> p;
  EXPECT_EQ(qc::reaching_law(p, 0.0), 0.0);
  for (double s = 1e-6; s < 1e3; s *= 1.7) {
    EXPECT_LT(qc::reaching_law(p, s), 0.0) << s;
    EXPECT_DOUBLE_EQ(qc::reaching_law(p, -s), -qc::reaching_law(p, s)) << s;
  }
}

TEST(ReachingLaw, MonotoneInAbsS) {
  const qc::ReachingLawParams<double> p;
  double prev = 0;
  for (double s = 1e-6; s < 1e3; s *= 1.05) {
    const double m = -qc::reaching_law(p, s);
    EXPECT_GT(m, prev) << s;
    prev = m;
  }
}

TEST(ReachingLaw, MatchesEquation12AtAPoint) {
  // Hand evaluation at s = 0.5 with Sec. 4.1 gains: Delta = -0.5.
  const qc::ReachingLawParams<double> p;
  const double d = -0.5;
  const double expect = -2 * 1.5 / (1 + std::exp(-1.2 * d)) * std::pow(0.5, 1.02) -
                        2 * 1.2 * std::exp(-1.4 * d) / (1 + std::exp(-1.4 * d)) * std::pow(0.5, 0.9);
  EXPECT_NEAR(qc::reaching_law(p, 0.5), expect, 1e-12);
}

TEST(ReachingLaw, BoundaryLayerReplacesSignInside) {
  qc::ReachingLawParams<double> p;
  p.boundary_layer = 0.1;
  qc::ReachingLawParams<double> sgn = p;
  sgn.boundary_layer = 0;
  EXPECT_NEAR(qc::reaching_law(p, 0.05), 0.5 * qc::reaching_law(sgn, 0.05), 1e-12);  // sat = s/width
  EXPECT_DOUBLE_EQ(qc::reaching_law(p, 0.5), qc::reaching_law(sgn, 0.5));
}

TEST(ReachingLaw, FiniteForHugeS) {
  const qc::ReachingLawParams<float> p;
  EXPECT_TRUE(std::isfinite(qc::reaching_law(p, 1e3f)));
  EXPECT_TRUE(std::isfinite(qc::reaching_law(p, -1e3f)));
}

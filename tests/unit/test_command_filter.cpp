// Command filter: the exact discretisation matches the continuous filter; a step settles with
// no overshoot (zeta = 1); derivatives are consistent with the value.
#include <gtest/gtest.h>

#include <cmath>

#include "qc/core/command_filter.hpp"

TEST(CommandFilter, StepResponseMatchesClosedForm) {
  const qc::CommandFilterParams<double> p{40, 1};
  const double h = 1e-3;
  const auto c = qc::command_filter_discretise(p, h);
  qc::CommandFilterState<double> st;
  qc::command_filter_step(c, st, 0.0);  // start at rest on 0
  for (int k = 1; k <= 200; ++k) {
    const auto out = qc::command_filter_step(c, st, 1.0);
    const double t = k * h, wn = 40;
    const double x1 = 1 - (1 + wn * t) * std::exp(-wn * t);  // critically damped step
    const double x2 = wn * wn * t * std::exp(-wn * t);
    EXPECT_NEAR(out.value, x1, 1e-9);
    EXPECT_NEAR(out.rate, x2, 1e-7);
    EXPECT_LE(out.value, 1.0 + 1e-12);
    EXPECT_NEAR(out.acc, wn * wn * (1 - x1) - 2 * wn * x2, 1e-6);
  }
}

TEST(CommandFilter, StartsOnTheInputWithoutTransient) {
  const auto c = qc::command_filter_discretise(qc::CommandFilterParams<float>{}, 1e-3f);
  qc::CommandFilterState<float> st;
  const auto out = qc::command_filter_step(c, st, 0.3f);
  EXPECT_FLOAT_EQ(out.value, 0.3f);
  EXPECT_FLOAT_EQ(out.rate, 0.0f);
}

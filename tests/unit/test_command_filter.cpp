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

// command_filter_step2 is two command_filter_step calls (bit for bit): started or not, each
// start on its own input, and the non-finite fallbacks (x1 -> r, x2 -> 0) element by element.
TEST(CommandFilter, PairedStepIsTwoSingleStepsExactly) {
  const auto c = qc::command_filter_discretise(qc::CommandFilterParams<float>{}, 1.0f / 16000.0f);
  const float inf = INFINITY, nan = std::nanf("");
  const float ra[] = {0.3f, -0.1f, 0.2f, 3e38f, inf, 0.05f, nan, 0.0f, -0.4f};
  const float rb[] = {-0.2f, 0.4f, 0.25f, 0.1f, 0.0f, -inf, 0.1f, nan, 0.3f};
  for (int start_b = 0; start_b < 2; ++start_b) {
    qc::CommandFilterState<float> a1, b1, a2, b2;
    if (start_b) {  // b already running, a not
      qc::command_filter_step(c, b1, 0.7f);
      qc::command_filter_step(c, b2, 0.7f);
    }
    for (int k = 0; k < 9; ++k) {
      const auto ea = qc::command_filter_step(c, a1, ra[k]);
      const auto eb = qc::command_filter_step(c, b1, rb[k]);
      qc::FilteredCommand<float> ga{}, gb{};
      qc::command_filter_step2(c, a2, b2, ra[k], rb[k], ga, gb);
      const float want[] = {ea.value, ea.rate, ea.acc, eb.value, eb.rate, eb.acc, a1.x1, a1.x2, b1.x1, b1.x2};
      const float got[] = {ga.value, ga.rate, ga.acc, gb.value, gb.rate, gb.acc, a2.x1, a2.x2, b2.x1, b2.x2};
      for (int i = 0; i < 10; ++i) {
        if (std::isnan(want[i])) {
          EXPECT_TRUE(std::isnan(got[i])) << "k " << k << " i " << i;
        } else {
          EXPECT_EQ(got[i], want[i]) << "k " << k << " i " << i;
        }
      }
      EXPECT_TRUE(a2.started && b2.started);
    }
  }
}

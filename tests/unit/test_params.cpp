// params_problem: both presets are inside the ranges the laws' per-tick code assumes, and each
// range violation is reported by name (the SIL then exits 2 instead of flying clamped values).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "qc/core/params.hpp"

TEST(Params, PresetsAreInRange) {
  EXPECT_EQ(qc::params_problem(qc::paper_params<double>()), nullptr);
  EXPECT_EQ(qc::params_problem(qc::flight_params<double>()), nullptr);
  EXPECT_EQ(qc::params_problem(qc::paper_params<float>()), nullptr);
  EXPECT_EQ(qc::params_problem(qc::flight_params<float>()), nullptr);
}

TEST(Params, EachOutOfRangeFieldIsNamed) {
  auto named = [](const qc::Params<double>& p, const char* field) {
    const char* why = qc::params_problem(p);
    return why != nullptr && std::string(why).find(field) != std::string::npos;
  };
  const qc::Params<double> ok = qc::paper_params<double>();
  auto p = ok; p.attitude.gamma = 2.5;                 EXPECT_TRUE(named(p, "attitude.gamma"));
  p = ok; p.attitude.gamma = std::nan("");             EXPECT_TRUE(named(p, "attitude.gamma"));
  p = ok; p.attitude.lambda(1) = 0;                    EXPECT_TRUE(named(p, "attitude.lambda"));
  p = ok; p.attitude.reach.alpha = 3;                  EXPECT_TRUE(named(p, "reach.alpha"));
  p = ok; p.attitude.reach.beta = -0.1;                EXPECT_TRUE(named(p, "reach.beta"));
  p = ok; p.attitude.reach.c1 = 100;                   EXPECT_TRUE(named(p, "reach.c1"));
  p = ok; p.attitude.reach.c2 = -1;                    EXPECT_TRUE(named(p, "reach.c2"));
  p = ok; p.attitude.s_limit = 1e20;                   EXPECT_TRUE(named(p, "s_limit"));
  p = ok; p.position.p = 0.5;                          EXPECT_TRUE(named(p, "position.p"));
  p = ok; p.position.q = 0.5;                          EXPECT_TRUE(named(p, "exponent of epsdot"));
  p = ok; p.position.v_epsdot(2) = -5;                 EXPECT_TRUE(named(p, "v_epsdot"));
  p = ok; p.thrust.uz_min = 0;                         EXPECT_TRUE(named(p, "thrust.uz_min"));
  p = ok; p.thrust.uz_min = std::nan("");              EXPECT_TRUE(named(p, "thrust.uz_min"));
}

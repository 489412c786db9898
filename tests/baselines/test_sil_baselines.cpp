// SIL regression tests of every controller (nftsmc, ibs-smc, smc, smc+ndo) in scenarios 1-3 with
// both parameter sets (float core, seed 1, 20 s, metric window 5-20 s, as `sim_host` defaults).
//
// Where the numbers come from: measured after the integration with main (fast kernels, 45 deg
// tilt limit, 1 m error clamp, baselines retuned by tools/tune_baselines.py) with
//   build/host/bin/sim_host --scenario S --params P --controller C
// reading summary.json "position_rms_m" (max over axes) and "settling_time_s".
// Thresholds: position RMS <= 1.5x measured; settling time <= 1.5x measured when it settled;
// the no-NDO SMC never settles in scenarios 2-3 (the paper's disturbances leave a ~0.4-0.7 m
// offset), which is asserted too. Plus the comparison's orderings that docs/comparison.md states.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <ostream>
#include <stdexcept>
#include <string>

#include "qc/sim/sil.hpp"

namespace {

struct Case {
  const char* params;
  const char* controller;
  int scenario;
  double rms_measured;     // max over x, y, z of the position RMS [m]
  double settle_measured;  // [s], < 0: never settled
};

void PrintTo(const Case& c, std::ostream* os) {
  *os << c.params << '/' << c.controller << "/s" << c.scenario;
}

// clang-format off
const Case kCases[] = {
    {"flight", "nftsmc",  1, 0.00581, 4.258},
    {"flight", "nftsmc",  2, 0.00988, 3.573},
    {"flight", "nftsmc",  3, 0.01050, 3.619},
    {"flight", "ibs-smc", 1, 0.00636, 4.163},
    {"flight", "ibs-smc", 2, 0.06140, -1},
    {"flight", "ibs-smc", 3, 0.06094, -1},
    {"flight", "smc",     1, 0.01604, 4.091},
    {"flight", "smc",     2, 3.10283, -1},
    {"flight", "smc",     3, 3.14678, -1},
    {"flight", "smc+ndo", 1, 0.01617, 4.095},
    {"flight", "smc+ndo", 2, 0.03601, 3.935},
    {"flight", "smc+ndo", 3, 0.03652, 4.075},
    {"paper", "nftsmc",  1, 0.00153, 1.937},
    {"paper", "nftsmc",  2, 0.00316, 1.646},
    {"paper", "nftsmc",  3, 0.00416, 1.664},
    {"paper", "ibs-smc", 1, 0.00116, 1.900},
    {"paper", "ibs-smc", 2, 0.02895, 3.892},
    {"paper", "ibs-smc", 3, 0.02921, 3.961},
    {"paper", "smc",     1, 0.00431, 1.895},
    {"paper", "smc",     2, 0.36159, -1},
    {"paper", "smc",     3, 0.36006, -1},
    {"paper", "smc+ndo", 1, 0.00431, 1.895},
    {"paper", "smc+ndo", 2, 0.00898, 1.795},
    {"paper", "smc+ndo", 3, 0.00914, 1.786},
};
// clang-format on

qc::sim::SilSummary run(const char* params, const char* controller, int scenario) {
  qc::sim::SilConfig cfg;
  cfg.params = params;
  cfg.controller = controller;
  cfg.scenario = scenario;
  cfg.actuators = std::string(params) == "paper" ? qc::sim::ActuatorMode::Ideal : qc::sim::ActuatorMode::Rotors;
  return qc::sim::run_sil(cfg);
}

double max_rms(const qc::sim::SilSummary& s) { return *std::max_element(s.pos_rms.begin(), s.pos_rms.end()); }

class SilBaselines : public ::testing::TestWithParam<Case> {};

TEST_P(SilBaselines, StaysWithinRegressionBounds) {
  const Case& c = GetParam();
  const qc::sim::SilSummary s = run(c.params, c.controller, c.scenario);
  ASSERT_TRUE(s.finite);
  ASSERT_FALSE(s.diverged);
  EXPECT_LE(max_rms(s), 1.5 * c.rms_measured);
  for (double v : s.u_effort) EXPECT_TRUE(std::isfinite(v));
  for (double v : s.pos_iae) EXPECT_TRUE(std::isfinite(v));
  if (c.settle_measured > 0) {
    EXPECT_GT(s.settling_time_s, 0.0);
    EXPECT_LE(s.settling_time_s, 1.5 * c.settle_measured);
  } else {
    EXPECT_LT(s.settling_time_s, 0.0);       // never settles: no disturbance rejection
    EXPECT_GE(max_rms(s), 0.5 * c.rms_measured);
  }
}

std::string case_name(const ::testing::TestParamInfo<Case>& info) {
  std::string n = std::string(info.param.params) + "_" + info.param.controller + "_s" +
                  std::to_string(info.param.scenario);
  for (char& ch : n)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return n;
}

INSTANTIATE_TEST_SUITE_P(AllControllers, SilBaselines, ::testing::ValuesIn(kCases), case_name);

// The claims docs/comparison.md makes from the measured table (scenario 2, seed 1):
// NFTSMC + NDO has the smallest position RMS in both sets and settles first; without an NDO
// IBS-SMC keeps a bounded error (RMS 6x NFTSMC's with rotors, never within 0.1 m for good) and
// the classic SMC never settles.
TEST(SilComparison, ScenarioTwoOrderingsStatedInTheComparison) {
  for (const char* p : {"flight", "paper"}) {
    const auto nft = run(p, "nftsmc", 2), ibs = run(p, "ibs-smc", 2), smc = run(p, "smc", 2);
    EXPECT_LT(max_rms(nft), max_rms(ibs)) << p;
    EXPECT_LT(max_rms(ibs), max_rms(smc)) << p;
    EXPECT_LT(smc.settling_time_s, 0.0) << p;
    EXPECT_GT(nft.settling_time_s, 0.0) << p;
    if (std::string(p) == "paper") {
      EXPECT_LT(nft.settling_time_s, ibs.settling_time_s) << p;
    } else {
      EXPECT_LT(ibs.settling_time_s, 0.0) << p;
    }
  }
}

TEST(SilComparison, UnknownControllerIsRejected) {
  qc::sim::SilConfig cfg;
  cfg.controller = "pid";
  EXPECT_THROW(qc::sim::run_sil(cfg), std::invalid_argument);
}

TEST(SilComparison, BaselineOverridesChangeOnlyBaselines) {
  qc::sim::SilConfig cfg;
  cfg.duration_s = 5;
  cfg.metric_window_s = {1, 5};
  cfg.baseline_bw = 2.0;
  const auto nft_a = qc::sim::run_sil(cfg);
  cfg.baseline_bw = 0;
  const auto nft_b = qc::sim::run_sil(cfg);
  EXPECT_EQ(nft_a.pos_rms, nft_b.pos_rms);  // NFTSMC ignores the knob
  cfg.controller = "smc";
  const auto smc_default = qc::sim::run_sil(cfg);
  cfg.baseline_bw = 2.0;
  const auto smc_w2 = qc::sim::run_sil(cfg);
  EXPECT_NE(smc_default.pos_rms, smc_w2.pos_rms);
  cfg.baseline_bw = 0;
  cfg.baseline_eta = 3.0;
  const auto smc_eta3 = qc::sim::run_sil(cfg);
  EXPECT_NE(smc_default.pos_rms, smc_eta3.pos_rms);
  cfg.controller = "nftsmc";
  EXPECT_EQ(qc::sim::run_sil(cfg).pos_rms, nft_b.pos_rms);  // NFTSMC ignores eta too
}

}  // namespace

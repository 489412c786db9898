// The ControllerKind runtime switch in qc::Controller: names, dispatch, d_hat use, reset.
#include <gtest/gtest.h>

#include <cmath>

#include "qc/core/controller.hpp"

namespace {

using qc::ControllerKind;
using qc::Vec3;

TEST(ControllerKind, NamesRoundTrip) {
  for (ControllerKind k : {ControllerKind::Nftsmc, ControllerKind::IbsSmc, ControllerKind::Smc,
                           ControllerKind::SmcNdo}) {
    ControllerKind back = ControllerKind::Nftsmc;
    ASSERT_TRUE(qc::controller_kind_from_name(qc::controller_kind_name(k), &back));
    EXPECT_EQ(back, k);
  }
  ControllerKind k = ControllerKind::Smc;
  EXPECT_FALSE(qc::controller_kind_from_name("ibs", &k));
  EXPECT_FALSE(qc::controller_kind_from_name("smcx", &k));
  EXPECT_FALSE(qc::controller_kind_from_name("", &k));
  EXPECT_EQ(k, ControllerKind::Smc);
  EXPECT_STREQ(qc::controller_kind_name(ControllerKind::IbsSmc), "ibs-smc");
}

TEST(ControllerKind, DefaultIsNftsmcInBothPresets) {
  EXPECT_EQ(qc::paper_params<double>().controller, ControllerKind::Nftsmc);
  EXPECT_EQ(qc::flight_params<float>().controller, ControllerKind::Nftsmc);
}

TEST(ControllerKind, IbsIntegratorLimitIsThreeTimesTheSteadyValue) {
  const qc::IbsSmcGains<double> g = qc::paper_params<double>().ibs_position.gains;
  // Steady chi for a constant d: d / (lambda (k + eta/phi)); limit = 3x that for d = 3.
  EXPECT_NEAR(g.chi_limit, 9.0 / (g.lambda(0) * (g.k(0) + g.eta(0) / g.boundary_layer)), 1e-12);
}

TEST(ControllerKind, PresetsShareTheNftsmcLimits) {
  const qc::Params<double> p = qc::flight_params<double>();
  EXPECT_EQ(p.smc_position.output_limit, p.position.output_limit);
  EXPECT_EQ(p.ibs_position.output_limit, p.position.output_limit);
  EXPECT_EQ(p.smc_attitude.output_limit, p.attitude.output_limit);
  EXPECT_EQ(p.ibs_attitude.output_limit, p.attitude.output_limit);
  EXPECT_EQ(p.smc_position.e_limit, p.position.eps_limit);
  // Tuning rule: attitude bandwidth = 5x position bandwidth.
  EXPECT_DOUBLE_EQ(p.smc_attitude.gains.c(0), 5 * p.smc_position.gains.c(0));
  EXPECT_DOUBLE_EQ(p.ibs_attitude.gains.k(0), 5 * p.ibs_position.gains.k(0));
}

qc::State<double> offset_state() {
  qc::State<double> x;
  x.euler = Vec3<double>(0.05, -0.03, 0.2);
  x.euler_rate = Vec3<double>(0.1, 0.2, -0.1);
  x.pos = Vec3<double>(0.3, 0.8, -0.2);
  x.vel = Vec3<double>(0.5, -0.2, 1.0);
  return x;
}

// KindRun a few outer+inner steps of a controller of the given kind at a fixed state.
struct KindRun {
  qc::Controller<double> c;
  qc::InnerOutput<double> inner;
};

KindRun run_steps(ControllerKind kind, int steps) {
  qc::Params<double> p = qc::flight_params<double>();
  p.controller = kind;
  KindRun run{qc::Controller<double>(p, 1000.0, 250.0), {}};
  const qc::Reference<double> r = qc::trajectory_at(p.trajectory, 0.0);
  const qc::State<double> x = offset_state();
  for (int n = 0; n < steps; ++n) {
    if (n % 4 == 0) run.c.outer_step(x, r);
    run.inner = run.c.inner_step(x, r);
  }
  return run;
}

TEST(ControllerKind, DispatchRunsTheSelectedLaw) {
  const qc::Params<double> p = qc::flight_params<double>();
  const qc::State<double> x = offset_state();
  const qc::Reference<double> r = qc::trajectory_at(p.trajectory, 0.0);
  const qc::ModelCoefficients<double> m = qc::model_coefficients(p.airframe);
  const Vec3<double> zero = Vec3<double>::Zero();
  const auto expect = qc::position_smc(p.smc_position, x.pos, x.vel, r, qc::position_drift(m, x.vel), zero);
  EXPECT_EQ(run_steps(ControllerKind::Smc, 1).c.state().outer.law.u, expect.u);
  const qc::IbsSmcState<double> st0{};
  const auto expect_ibs =
      qc::position_ibs_smc(p.ibs_position, st0, x.pos, x.vel, r, qc::position_drift(m, x.vel), zero);
  EXPECT_EQ(run_steps(ControllerKind::IbsSmc, 1).c.state().outer.law.u, expect_ibs.u);
  const KindRun nft = run_steps(ControllerKind::Nftsmc, 1);
  const auto expect_nft = qc::position_nftsmc(p.position, x.pos, x.vel, r, qc::position_drift(m, x.vel),
                                              nft.c.state().outer.d_hat);
  EXPECT_EQ(nft.c.state().outer.law.u, expect_nft.u);
}

TEST(ControllerKind, OnlyNdoVariantsUseTheEstimate) {
  // After a few hundred steps at a fixed (non-equilibrium) state the NDOs estimate non-zero d.
  // The state is held fixed, so the NDOs see an unexplained acceleration and estimate d != 0.
  // The position loops then differ, and so do the attitude references; compare the yaw channel,
  // whose reference (psi_d) does not depend on the position loop.
  const KindRun smc = run_steps(ControllerKind::Smc, 400);
  const KindRun smc_ndo = run_steps(ControllerKind::SmcNdo, 400);
  ASSERT_GT(smc.c.state().outer.d_hat.norm(), 1e-3);  // the NDO runs (logged) for the plain baseline too
  ASSERT_GT(std::fabs(smc.inner.d_hat(2)), 1e-3);
  EXPECT_NEAR(smc_ndo.inner.law.u(2), smc.inner.law.u(2) - smc_ndo.inner.d_hat(2), 1e-9);
}

TEST(ControllerKind, IbsIntegratorsAdvanceAndReset) {
  KindRun ibs = run_steps(ControllerKind::IbsSmc, 40);
  EXPECT_GT(ibs.c.state().ibs_position.chi.norm(), 0.0);
  EXPECT_GT(ibs.c.state().ibs_attitude.chi.norm(), 0.0);
  const double lim = qc::flight_params<double>().ibs_position.gains.chi_limit;
  EXPECT_GT(lim, 0.0);
  for (int i = 0; i < 3; ++i) EXPECT_LE(std::fabs(ibs.c.state().ibs_position.chi(i)), lim);
  ibs.c.reset();
  EXPECT_EQ(ibs.c.state().ibs_position.chi, Vec3<double>::Zero());
  EXPECT_EQ(ibs.c.state().ibs_attitude.chi, Vec3<double>::Zero());
  // The other kinds never touch the integrators.
  EXPECT_EQ(run_steps(ControllerKind::Smc, 40).c.state().ibs_position.chi, Vec3<double>::Zero());
}

TEST(ControllerKind, SwitchInFlightResetsTheIntegratorsAndTakesEffect) {
  KindRun ibs = run_steps(ControllerKind::IbsSmc, 40);
  ASSERT_GT(ibs.c.state().ibs_position.chi.norm(), 0.0);
  ibs.c.set_controller(ControllerKind::Smc);
  EXPECT_EQ(ibs.c.controller_kind(), ControllerKind::Smc);
  EXPECT_EQ(ibs.c.state().ibs_position.chi, Vec3<double>::Zero());
  EXPECT_EQ(ibs.c.state().ibs_attitude.chi, Vec3<double>::Zero());
  const qc::Params<double> p = qc::flight_params<double>();
  const qc::State<double> x = offset_state();
  const qc::Reference<double> r = qc::trajectory_at(p.trajectory, 0.0);
  ibs.c.outer_step(x, r);
  const qc::ModelCoefficients<double> m = qc::model_coefficients(p.airframe);
  const auto expect =
      qc::position_smc(p.smc_position, x.pos, x.vel, r, qc::position_drift(m, x.vel), Vec3<double>(Vec3<double>::Zero()));
  EXPECT_EQ(ibs.c.state().outer.law.u, expect.u);
}

TEST(ControllerKind, EveryKindIsFiniteInFloat) {
  for (ControllerKind k : {ControllerKind::Nftsmc, ControllerKind::IbsSmc, ControllerKind::Smc,
                           ControllerKind::SmcNdo}) {
    qc::Params<float> p = qc::paper_params<float>();
    p.controller = k;
    qc::Controller<float> c(p, 20000.0f, 1000.0f);
    qc::State<float> x;
    x.pos = Vec3<float>(0.0f, -1.0f, 0.0f);
    const qc::Reference<float> r = qc::trajectory_at(p.trajectory, 0.0);
    for (int n = 0; n < 100; ++n) {
      if (n % 20 == 0) c.outer_step(x, r);
      const auto& o = c.inner_step(x, r);
      for (int i = 0; i < 4; ++i) ASSERT_TRUE(std::isfinite(o.u_cmd(i))) << qc::controller_kind_name(k);
    }
  }
}

}  // namespace

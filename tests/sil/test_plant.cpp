// The plant's sensor-side outputs: a gyro sees body rates, an accelerometer the specific force,
// which for thrust along body z with no drag is [0 0 U4] in body axes at any attitude.
#include <gtest/gtest.h>

#include <cmath>

#include "qc/core/params.hpp"
#include "qc/sim/plant.hpp"

TEST(Plant, SpecificForceIsThrustAlongBodyZ) {
  qc::sim::Plant plant(qc::luukkonen_airframe<double>(), qc::sim::ActuatorMode::Ideal);
  plant.mutable_state().euler = {0.3, -0.2, 1.0};
  plant.set_command({0, 0, 0, 12.0}, {0, 0, 0, 0});
  plant.step(0.0, 1e-4, [](double) { return qc::sim::Disturbance{}; });
  plant.mutable_state().euler = {0.3, -0.2, 1.0};  // the force was taken at the step's start
  const auto f = plant.specific_force();
  EXPECT_NEAR(f[0], 0.0, 1e-9);
  EXPECT_NEAR(f[1], 0.0, 1e-9);
  EXPECT_NEAR(f[2], 12.0, 1e-9);
}

TEST(Plant, BodyRatesOfAPureYawRate) {
  qc::sim::Plant plant(qc::luukkonen_airframe<double>(), qc::sim::ActuatorMode::Ideal);
  plant.mutable_state().euler = {0.0, 0.4, 0.0};
  plant.mutable_state().rate = {0.0, 0.0, 2.0};
  const auto pqr = plant.body_rates();
  EXPECT_NEAR(pqr[0], -std::sin(0.4) * 2.0, 1e-12);
  EXPECT_NEAR(pqr[1], 0.0, 1e-12);
  EXPECT_NEAR(pqr[2], std::cos(0.4) * 2.0, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// The SIL's plant (Plant::advance with a DisturbanceGrid) against the reference formulation
// (Plant::step_reference: libm sin/cos at every stage, divisions, d(t) at every stage time).
// They integrate the same equations with the same RK4 and differ only by rounding: carried
// sin/cos (angle addition, truncation < 1e-17), multiplications by precomputed reciprocals, the
// closed form of RK4 on the linear motor lag, phasor sines of the disturbance.
#include <random>

#include "qc/sim/scenario.hpp"
#include "qc/sim/sil.hpp"

namespace {
using qc::sim::ActuatorMode;
using qc::sim::Disturbance;
using qc::sim::Plant;
using qc::sim::PlantState;

double max_state_diff(const PlantState& a, const PlantState& b, double* rotor_diff = nullptr) {
  double m = 0, mr = 0;
  for (int i = 0; i < 3; ++i)
    m = std::fmax(m, std::fmax(std::fmax(std::fabs(a.euler[i] - b.euler[i]), std::fabs(a.rate[i] - b.rate[i])),
                               std::fmax(std::fabs(a.pos[i] - b.pos[i]), std::fabs(a.vel[i] - b.vel[i]))));
  for (int i = 0; i < 4; ++i) mr = std::fmax(mr, std::fabs(a.rotor[i] - b.rotor[i]));
  if (rotor_diff) *rotor_diff = mr;
  return m;
}

PlantState random_state(std::mt19937_64& rng, double rate_scale, double hover) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  PlantState x;
  for (int i = 0; i < 3; ++i) {
    x.euler[i] = 3.0 * u(rng);
    x.rate[i] = rate_scale * u(rng);
    x.pos[i] = 50.0 * u(rng);
    x.vel[i] = 5.0 * u(rng);
  }
  for (int i = 0; i < 4; ++i) x.rotor[i] = hover * (1.0 + 0.8 * u(rng));  // crosses both limits
  return x;
}
}  // namespace

// One step from random states, every actuator mode, Euler rates up to 1, 30 and 1000 rad/s (all
// branches of the small-increment series and libm), a faulted rotor; both kernels (AVX2 where
// the CPU has it, SSE2). advance() takes the stage values of sin/cos from the RK4 stages of the
// carried (sin, cos) states, the reference from libm at the stage angles: two RK4 schemes for
// the same ODE, apart by O((h r)^5) per step. Measured (printed): ~2e-14 up to 30 rad/s
// (rounding; h r <= 3e-3), 1.4e-9 at 1000 rad/s (h r = 0.1: (h r)^5 / 5! = 8e-8 is the size of
// RK4's own truncation there, the reference is no closer to the exact solution). Tolerances:
// 1e-12 (relative to max(1, |x|)) up to 30 rad/s, ~50x the measured; 1e-7 at 1000 rad/s.
TEST(PlantReference, OneStepAgreesWithReference) {
  const qc::Airframe<double> af = qc::luukkonen_airframe<double>();
  const double hover = std::sqrt(af.mass * af.gravity / (4.0 * af.kappa));
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const bool avx2 : {true, false})
    for (const double rate_scale : {1.0, 30.0, 1000.0}) {
      double worst = 0;
      for (const ActuatorMode mode : {ActuatorMode::Rotors, ActuatorMode::Ideal})
        for (int fault = -1; fault < 4; ++fault)
          for (int trial = 0; trial < 40; ++trial) {
            Plant a(af, mode), b(af, mode);
            const bool used = a.set_avx2(avx2);
            if (avx2 && !used) GTEST_SKIP() << "no AVX2 on this CPU";
            a.mutable_state() = b.mutable_state() = random_state(rng, rate_scale, hover);
            const std::array<double, 4> uc = {20 * u(rng), 20 * u(rng), 5 * u(rng), 10 + 5 * u(rng)};
            const std::array<double, 4> wc = {hover * (1 + u(rng)), hover * (1 + u(rng)), hover * (1 + u(rng)),
                                              hover * (1 + u(rng))};
            a.set_command(uc, wc);
            b.set_command(uc, wc);
            if (fault >= 0) {
              a.set_rotor_fault(fault, 300.0);
              b.set_rotor_fault(fault, 300.0);
            }
            const double t = 100 * (1 + u(rng));
            const auto d = [](double tau) { return qc::sim::DisturbanceModel::paper(tau); };
            a.step(t, 1e-4, d);
            b.step_reference(t, 1e-4, d);
            const PlantState& xa = a.state();
            const PlantState& xb = b.state();
            const auto rel = [](double p, double q) { return std::fabs(p - q) / std::fmax(1.0, std::fabs(q)); };
            for (int i = 0; i < 3; ++i)
              worst = std::fmax(worst, std::fmax(std::fmax(rel(xa.euler[i], xb.euler[i]), rel(xa.rate[i], xb.rate[i])),
                                                 std::fmax(rel(xa.pos[i], xb.pos[i]), rel(xa.vel[i], xb.vel[i]))));
            for (int i = 0; i < 4; ++i) worst = std::fmax(worst, rel(xa.rotor[i], xb.rotor[i]));
            // The sensor outputs use the carried sin/cos.
            const auto pa = a.body_rates(), pb = b.body_rates();
            const auto fa = a.specific_force(), fb = b.specific_force();
            for (int i = 0; i < 3; ++i) worst = std::fmax(worst, std::fmax(rel(pa[i], pb[i]), rel(fa[i], fb[i])));
          }
      std::printf("one RK4 step (%s), rates up to %.0f rad/s: max relative difference %.3g\n", avx2 ? "AVX2" : "SSE2",
                  rate_scale, worst);
      EXPECT_LT(worst, rate_scale <= 30 ? 1e-12 : 1e-7);
    }
}

// The two kernels against each other, 2 s open loop: they run the same IEEE operations lane by
// lane (no FMA), so the results are identical and do not depend on which one the CPU gets. The
// AVX2 kernel is checked in both of its builds (16 and, where the CPU has AVX-512VL, 32 registers).
TEST(PlantReference, Avx2AndSse2KernelsAgree) {
  const qc::Airframe<double> af = qc::luukkonen_airframe<double>();
  const double hover = std::sqrt(af.mass * af.gravity / (4.0 * af.kappa));
  const qc::sim::DisturbanceModel model(qc::sim::scenario_spec(2), 3.0, 1);
  for (const bool wide : {true, false}) {
    Plant a(af, ActuatorMode::Rotors), b(af, ActuatorMode::Rotors);
    if (!a.set_avx2(true)) GTEST_SKIP() << "no AVX2 on this CPU";
    if (a.set_wide_registers(wide) != wide) continue;  // no AVX-512VL on this CPU
    b.set_avx2(false);
    a.mutable_state().rotor = b.mutable_state().rotor = {hover, hover, hover, hover};
    qc::sim::DisturbanceGrid grid(model, 1e-4, 10);
    double worst = 0;
    for (int k = 0; k < 2000; ++k) {
      const double t = double(k) * 1e-3, s = 30.0 * std::sin(3.0 * t);
      const std::array<double, 4> wc = {hover + s, hover - 0.5 * s, hover + 0.8 * s, hover - s};
      a.set_command({}, wc);
      b.set_command({}, wc);
      const qc::sim::StageDisturbance* g = grid.fill(t);
      a.advance(1e-4, 10, g);
      b.advance(1e-4, 10, g);
      worst = std::fmax(worst, max_state_diff(a.state(), b.state()));
    }
    std::printf("AVX2 (%d registers) vs SSE2 kernel, 2 s open loop: max state difference %.3g\n", wide ? 32 : 16,
                worst);
    EXPECT_EQ(worst, 0.0);
  }
}

// The table's AVX2 and SSE2 fills: the same operations lane by lane, identical tables.
TEST(PlantReference, DisturbanceGridAvx2AndSse2Agree) {
  const qc::sim::DisturbanceModel model(qc::sim::scenario_spec(3), 3.0, 1);
  qc::sim::DisturbanceGrid a(model, 1e-4, 10), b(model, 1e-4, 10);
  if (!a.set_avx2(true)) GTEST_SKIP() << "no AVX2 on this CPU";
  b.set_avx2(false);
  for (int k = 0; k < 2000; ++k) {
    const qc::sim::StageDisturbance* ga = a.fill(double(k) * 1e-3);
    const qc::sim::StageDisturbance* gb = b.fill(double(k) * 1e-3);
    for (int m = 0; m < a.size(); ++m)
      for (int i = 0; i < 4; ++i) {
        ASSERT_EQ(ga[m].rot[i], gb[m].rot[i]);
        ASSERT_EQ(ga[m].trans[i], gb[m].trans[i]);
        ASSERT_EQ(std::signbit(ga[m].rot[i]), std::signbit(gb[m].rot[i]));
        ASSERT_EQ(std::signbit(ga[m].trans[i]), std::signbit(gb[m].trans[i]));
      }
  }
}

// The disturbance table against the model evaluated at the reference's stage times, over 30 s of
// 1 ms periods (scenario 2 and 3, and scaled x2). Measured (printed): ~1e-15. Tolerance 1e-12.
TEST(PlantReference, DisturbanceGridAgreesWithModel) {
  for (const int scen : {2, 3})
    for (const double scale : {1.0, 2.0}) {
      qc::sim::ScenarioSpec spec = qc::sim::scenario_spec(scen);
      spec.disturbance_scale = scale;
      const qc::sim::DisturbanceModel model(spec, 30.0, 1);
      const int n = 10;
      const double period = 1e-3, h = period / n;
      qc::sim::DisturbanceGrid grid(model, h, n);
      double worst = 0;
      for (int k = 0; k < 30000; ++k) {
        const double t = double(k) * period;
        const qc::sim::StageDisturbance* g = grid.fill(t);
        for (int j = 0; j < n; ++j) {
          const Disturbance ref[3] = {model(t + j * h), model(t + j * h + 0.5 * h), model(t + j * h + h)};
          for (int s = 0; s < 3; ++s) {
            const Disturbance gs = qc::sim::disturbance_of(g[2 * j + s]);
            for (int i = 0; i < 6; ++i) worst = std::fmax(worst, std::fabs(gs[i] - ref[s][i]));
          }
        }
      }
      std::printf("scenario %d x%.0f: grid vs model max difference %.3g\n", scen, scale, worst);
      EXPECT_LT(worst, 1e-12);
    }
}

// Open loop, 2 s of 10 kHz steps with a varying rotor command (a slow tumble): the rounding
// differences of single steps stay at rounding level over 20,000 steps. Measured (printed):
// ~1e-13 m. Tolerance 1e-9 (position, angle, rates, velocity), 1e-9 rad/s rotor speeds.
TEST(PlantReference, OpenLoopTrajectoryAgreesWithReference) {
  for (const bool avx2 : {true, false}) {
  const qc::Airframe<double> af = qc::luukkonen_airframe<double>();
  const double hover = std::sqrt(af.mass * af.gravity / (4.0 * af.kappa));
  const qc::sim::DisturbanceModel model(qc::sim::scenario_spec(2), 3.0, 1);
  Plant a(af, ActuatorMode::Rotors), b(af, ActuatorMode::Rotors);
  if (a.set_avx2(avx2) != avx2) continue;  // no AVX2 on this CPU
  a.mutable_state().rotor = b.mutable_state().rotor = {hover, hover, hover, hover};
  const int n = 10;
  const double period = 1e-3, h = period / n;
  qc::sim::DisturbanceGrid grid(model, h, n);
  double worst = 0, worst_rotor = 0;
  for (int k = 0; k < 2000; ++k) {
    const double t = double(k) * period;
    const double s = 30.0 * std::sin(3.0 * t);
    const std::array<double, 4> wc = {hover + s, hover - 0.5 * s, hover + 0.8 * s, hover - s};
    a.set_command({}, wc);
    b.set_command({}, wc);
    a.advance(h, n, grid.fill(t));
    for (int j = 0; j < n; ++j) b.step_reference(t + j * h, h, model);
    double r = 0;
    worst = std::fmax(worst, max_state_diff(a.state(), b.state(), &r));
    worst_rotor = std::fmax(worst_rotor, r);
  }
  std::printf("open loop 2 s (%s): max state difference %.3g, rotor %.3g rad/s; final |psi| %.3g\n",
              avx2 ? "AVX2" : "SSE2", worst, worst_rotor, std::fabs(b.state().euler[2]));
  EXPECT_LT(worst, 1e-9);
  EXPECT_LT(worst_rotor, 1e-9);
  }
}

// Closed loop: the whole SIL with both plants. The float core quantises what it reads to float,
// so a rounding-level plant difference now and then flips a float rounding of a sensor value and
// the (chattering) laws carry it on: the closed-loop differences are those of a rounding change,
// far above the plant's own ~1e-14. Measured (printed): scenario 2 flight 1.0e-7 m, 1.7e-7 rad;
// scenario 3 flight 9.3e-8 m, 1.8e-7 rad; scenario 2 paper (20 kHz, the sensitive chattering
// set) 1.5e-12 m here, 2e-7 m and 1.8e-5 rad with an earlier version of the kernels (the size a
// flipped float rounding reaches in that set). Tolerances: 1e-5 m and 1e-4 rad on the logged trajectory, 1e-5 (m, rad, NDO units)
// on the summary RMS figures: an order of magnitude below the 1e-4 m of
// FloatCoreMatchesDoubleReference and two below the 1 mm / 1 mrad of sil.fast_math_matches_libm
// (the other two rounding-level changes this SIL is checked against), and 1e-3 of the smallest
// regression threshold (kPaperRmsLimit, 0.02 m).
TEST(PlantReference, SilTrajectoryAgreesWithReferencePlant) {
  struct Case {
    int scenario;
    const char* params;
    double duration;
  };
  for (const Case& cs : {Case{2, "flight", 20.0}, Case{3, "flight", 20.0}, Case{2, "paper", 5.0}}) {
    qc::sim::SilConfig c;
    c.scenario = cs.scenario;
    c.params = cs.params;
    c.actuators = std::string(cs.params) == "paper" ? ActuatorMode::Ideal : ActuatorMode::Rotors;
    c.duration_s = cs.duration;
    c.metric_window_s = {std::min(5.0, cs.duration / 2), cs.duration};
    std::vector<qc::sim::SilSample> ref, fast;
    c.reference_plant = true;
    const qc::sim::SilSummary sr = qc::sim::run_sil(c, [&](const qc::sim::SilSample& s) { ref.push_back(s); });
    c.reference_plant = false;
    const qc::sim::SilSummary sf = qc::sim::run_sil(c, [&](const qc::sim::SilSample& s) { fast.push_back(s); });
    ASSERT_EQ(ref.size(), fast.size());
    double dpos = 0, datt = 0, dmetric = 0;
    for (std::size_t k = 0; k < ref.size(); ++k)
      for (int i = 0; i < 3; ++i) {
        dpos = std::fmax(dpos, std::fabs(ref[k].x.pos[i] - fast[k].x.pos[i]));
        datt = std::fmax(datt, std::fabs(ref[k].x.euler[i] - fast[k].x.euler[i]));
      }
    for (int i = 0; i < 3; ++i) {
      dmetric = std::fmax(dmetric, std::fabs(sr.pos_rms[i] - sf.pos_rms[i]));
      dmetric = std::fmax(dmetric, std::fabs(sr.pos_max[i] - sf.pos_max[i]));
      dmetric = std::fmax(dmetric, std::fabs(sr.att_rms[i] - sf.att_rms[i]));
    }
    for (int i = 0; i < 6; ++i) dmetric = std::fmax(dmetric, std::fabs(sr.ndo_rms[i] - sf.ndo_rms[i]));
    std::printf("SIL scenario %d %s %.0f s, plant vs reference plant: max |dpos| %.3g m, |datt| %.3g rad, "
                "RMS/max figures %.3g; settling %.4f vs %.4f s\n",
                cs.scenario, cs.params, cs.duration, dpos, datt, dmetric, sf.settling_time_s, sr.settling_time_s);
    EXPECT_LT(dpos, 1e-5);
    EXPECT_LT(datt, 1e-4);
    EXPECT_LT(dmetric, 1e-5);
    EXPECT_NEAR(sf.settling_time_s, sr.settling_time_s, 0.0011);  // one tick
    EXPECT_EQ(sf.diverged, sr.diverged);
  }
}

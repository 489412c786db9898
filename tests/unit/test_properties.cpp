// Property tests over random and adversarial states: the whole controller (both loops, Eq.(39),
// mixer) gives finite, bounded outputs for any finite state, for both parameter sets and scalars.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "qc/core/controller.hpp"

namespace {

template <class T> struct Harness {
  qc::Controller<T> ctrl;
  explicit Harness(const qc::Params<T>& p) : ctrl(p, p.inner_rate_hz, p.outer_rate_hz) {}
  void check(const qc::State<T>& x, const qc::Reference<T>& r) {
    ctrl.outer_step(x, r);
    const auto& o = ctrl.inner_step(x, r);
    const auto& af = ctrl.params().airframe;
    for (int i = 0; i < 4; ++i) {
      ASSERT_TRUE(std::isfinite(o.u_cmd(i))) << i;
      ASSERT_TRUE(std::isfinite(o.u_applied(i))) << i;
      ASSERT_GE(o.mixer.rotor_speed(i), af.rotor_min * T(0.999));
      ASSERT_LE(o.mixer.rotor_speed(i), af.rotor_max * T(1.001));
    }
    for (int i = 0; i < 3; ++i) {
      ASSERT_LE(std::fabs(o.u_cmd(i)), ctrl.params().attitude.output_limit);
      ASSERT_TRUE(std::isfinite(o.d_hat(i)) && std::isfinite(ctrl.state().outer.d_hat(i)));
      ASSERT_TRUE(std::isfinite(o.ref.angle(i)) && std::isfinite(o.ref.acc(i)));
    }
    ASSERT_GT(o.u_cmd(3), T(0));
    ASSERT_LE(o.u_cmd(3), ctrl.params().thrust.u4_max);
  }
};

template <class T> void random_states(const qc::Params<T>& p, unsigned seed) {
  Harness<T> h(p);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ang(-1.5, 1.5), yaw(-10, 10), rate(-30, 30), pos(-100, 100),
      vel(-40, 40), mag(-12, 12);
  for (int k = 0; k < 3000; ++k) {
    qc::State<T> x;
    x.euler = qc::Vec3<T>(T(ang(rng)), T(ang(rng)), T(yaw(rng)));
    // Rates spread over many decades, exactly zero some of the time (the singular case).
    for (int i = 0; i < 3; ++i) {
      const double r = rate(rng);
      x.euler_rate(i) = k % 5 == 0 ? T(0) : T(r * std::pow(10.0, -std::fabs(mag(rng))));
      x.vel(i) = k % 7 == 0 ? T(0) : T(vel(rng) * std::pow(10.0, -std::fabs(mag(rng)) / 2));
      x.pos(i) = T(pos(rng));
    }
    qc::Reference<T> r = qc::trajectory_at(p.trajectory, 0.01 * k);
    h.check(x, r);
  }
}

}  // namespace

TEST(Properties, RandomStatesFlightFloat) { random_states(qc::flight_params<float>(), 1); }
TEST(Properties, RandomStatesPaperFloat) { random_states(qc::paper_params<float>(), 2); }
TEST(Properties, RandomStatesFlightDouble) { random_states(qc::flight_params<double>(), 3); }
TEST(Properties, RandomStatesPaperDouble) { random_states(qc::paper_params<double>(), 4); }

TEST(Properties, SingularStartOfThePapersScenario) {
  // t = 0 of Sec. 4.2: zero state, psi_d = pi/3 (s3 != 0 with e3dot = 0), eps_y = -1, epsdot_y = 0.
  for (auto p : {qc::paper_params<float>(), qc::flight_params<float>()}) {
    Harness<float> h(p);
    h.check(qc::State<float>{}, qc::trajectory_at(p.trajectory, 0.0));
  }
}

TEST(Properties, ExtremeFiniteStates) {
  const float big = std::numeric_limits<float>::max() / 4;
  Harness<float> h(qc::flight_params<float>());
  qc::State<float> x;
  x.euler = qc::Vec3<float>(big, -big, big);
  x.euler_rate = qc::Vec3<float>::Constant(big);
  x.pos = qc::Vec3<float>::Constant(-big);
  x.vel = qc::Vec3<float>::Constant(big);
  h.check(x, qc::trajectory_at(qc::flight_params<float>().trajectory, 1.0));
  x.euler_rate = qc::Vec3<float>::Constant(std::numeric_limits<float>::denorm_min());
  h.check(x, qc::trajectory_at(qc::flight_params<float>().trajectory, 1.0));
}

// outer_step with the caller's euler_trig (as ControlTask::tick passes it) is outer_step on its
// own, bit for bit: Eq.(39)'s sin/cos of psi, and the no-inner-step path's thrust direction
// (two outer steps in a row), over random states, both parameter sets, with and without
// the NaN/Inf fallbacks.
namespace {
template <class T> void outer_step_trig_form(const qc::Params<T>& p, unsigned seed) {
  qc::Controller<T> a(p, p.inner_rate_hz, p.outer_rate_hz), b(p, p.inner_rate_hz, p.outer_rate_hz);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ang(-1.5, 1.5), yaw(-10, 10), rate(-30, 30), pos(-20, 20);
  auto same = [](T u, T v) { return std::memcmp(&u, &v, sizeof u) == 0; };
  for (int k = 0; k < 2000; ++k) {
    qc::State<T> x;
    x.euler = qc::Vec3<T>(T(ang(rng)), T(ang(rng)), T(yaw(rng)));
    for (int i = 0; i < 3; ++i) {
      x.euler_rate(i) = T(rate(rng));
      x.vel(i) = T(rate(rng));
      x.pos(i) = T(pos(rng));
    }
    if (k % 13 == 0) x.vel(k % 3) = std::numeric_limits<T>::infinity();
    if (k % 17 == 0) x.euler(2) = std::numeric_limits<T>::quiet_NaN();
    const qc::Reference<T> r = qc::trajectory_at(p.trajectory, 0.01 * k);
    const qc::EulerTrig<T> t = qc::euler_trig(x.euler);
    a.outer_step(x, r);
    b.outer_step(x, r, t);
    if (k % 4 != 0) {  // else two outer steps in a row next time (v_count = 0)
      a.inner_step(x, r, t);
      b.inner_step(x, r, t);
    }
    const auto &oa = a.state().outer, &ob = b.state().outer;
    ASSERT_TRUE(same(oa.thrust.u4, ob.thrust.u4) && same(oa.thrust.phi_d, ob.thrust.phi_d) &&
                same(oa.thrust.theta_d, ob.thrust.theta_d))
        << k;
    for (int i = 0; i < 3; ++i) {
      ASSERT_TRUE(same(oa.d_hat(i), ob.d_hat(i)) && same(oa.law.u(i), ob.law.u(i))) << k;
      ASSERT_TRUE(same(a.state().inner.u_cmd(i), b.state().inner.u_cmd(i))) << k;
    }
  }
}
}  // namespace
TEST(Properties, OuterStepWithTheCallersTrigIsTheSame) {
  outer_step_trig_form(qc::flight_params<float>(), 11);
  outer_step_trig_form(qc::paper_params<float>(), 12);
  outer_step_trig_form(qc::flight_params<double>(), 13);
}

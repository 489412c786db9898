#include "qc/sim/plant.hpp"

#include <algorithm>
#include <cmath>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__) && defined(__GNUC__)
#define QC_PLANT_AVX2 1
#include <immintrin.h>
#else
#define QC_PLANT_AVX2 0
#endif

namespace qc::sim {
namespace {

// sin d and cos d of a small increment d (an RK4 stage offset or a step's increment: h times an
// Euler rate), for sin(a + d) = sin a cos d + cos a sin d. Taylor series; truncation error
// (absolute, on a result of magnitude <= 1): |d| <= 1e-3 (rates up to 10 rad/s at h = 1e-4 s):
// d^5/120 <= 8.4e-18 (sin), d^6/720 <= 1.4e-21 (cos); |d| <= 0.05: d^9/9! <= 5.4e-18,
// d^10/10! <= 2.7e-20; beyond: libm. Each is far below the 1.1e-16 rounding unit of the result;
// the angle addition itself adds ~2 ulp.
constexpr double kSmall = 1e-3;
[[gnu::noinline]] void sincos_increment(double d, double& sd, double& cd) {
  const double d2 = d * d;
  if (std::fabs(d) <= kSmall) {
    sd = d - d * d2 * (1.0 / 6.0);
    cd = 1.0 - d2 * (0.5 - d2 * (1.0 / 24.0));
  } else if (std::fabs(d) <= 0.05) {
    sd = d - d * d2 * (1.0 / 6.0 - d2 * (1.0 / 120.0 - d2 * (1.0 / 5040.0)));
    cd = 1.0 - d2 * (0.5 - d2 * (1.0 / 24.0 - d2 * (1.0 / 720.0 - d2 * (1.0 / 40320.0))));
  } else {
    sd = std::sin(d);
    cd = std::cos(d);
  }
}

// Pairs of doubles (GCC/clang vector extension; SSE2 on x86-64): the kernel below works on
// (phi, theta), (psi, r), (p, q), (x, y), (z, vz), (vx, vy), (W1, W2), (W3, W4). Element-wise
// IEEE operations: the same results as the scalar code would give, op for op.
using v2 = double __attribute__((vector_size(16)));
[[gnu::always_inline]] inline v2 bc(double a) { return v2{a, a}; }
[[gnu::always_inline]] inline v2 swp(v2 a) { return v2{a[1], a[0]}; }
[[gnu::always_inline]] inline v2 load2(const double* p) { return v2{p[0], p[1]}; }
[[gnu::always_inline]] inline v2 clamp2(v2 a, v2 lo, v2 hi) {
#if defined(__SSE2__)
  return _mm_min_pd(_mm_max_pd(a, lo), hi);
#else
  return v2{std::min(std::max(a[0], lo[0]), hi[0]), std::min(std::max(a[1], lo[1]), hi[1])};
#endif
}

// (S, C) = sin, cos of two angles, advanced by the increments D.
[[gnu::always_inline]] inline void rotate2(v2 S, v2 C, v2 D, v2& So, v2& Co) {
  v2 sd, cd;
  if (std::fabs(D[0]) <= kSmall && std::fabs(D[1]) <= kSmall) {
    const v2 D2 = D * D;
    sd = D - D * D2 * bc(1.0 / 6.0);
    cd = bc(1.0) - D2 * (bc(0.5) - D2 * bc(1.0 / 24.0));
  } else {
    double s0, c0, s1, c1;
    sincos_increment(D[0], s0, c0);
    sincos_increment(D[1], s1, c1);
    sd = v2{s0, s1};
    cd = v2{c0, c1};
  }
  So = S * cd + C * sd;
  Co = C * cd - S * sd;
}

// T = (cos, sin) of one angle, advanced by d.
[[gnu::always_inline]] inline v2 rotate1(v2 T, double d) {
  double sd, cd;
  if (std::fabs(d) <= kSmall) {
    const double d2 = d * d;
    sd = d - d * d2 * (1.0 / 6.0);
    cd = 1.0 - d2 * (0.5 - d2 * (1.0 / 24.0));
  } else {
    sincos_increment(d, sd, cd);
  }
  return T * bc(cd) + swp(T) * v2{-1.0, 1.0} * bc(sd);  // (c cd - s sd, s cd + c sd)
}

}  // namespace

Plant::Plant(const Airframe<double>& af, ActuatorMode mode) : af_(af), mode_(mode) {
  gyro_[0] = (af.Iy - af.Iz) / af.Ix;
  gyro_[1] = (af.Iz - af.Ix) / af.Iy;
  gyro_[2] = (af.Ix - af.Iy) / af.Iz;
  damp_rate_[0] = af.J_phi / af.Ix;
  damp_rate_[1] = af.J_theta / af.Iy;
  damp_rate_[2] = af.J_psi / af.Iz;
  damp_vel_[0] = af.J_x / af.mass;
  damp_vel_[1] = af.J_y / af.mass;
  damp_vel_[2] = af.J_z / af.mass;
  const double lk = af.arm * af.kappa;
  u_roll_ = lk / af.Ix;
  u_pitch_ = lk / af.Iy;
  u_yaw_ = af.tau / af.Iz;
  u_thrust_ = af.kappa / af.mass;
  if (af.motor_time_constant > 0.0) inv_motor_tc_ = 1.0 / af.motor_time_constant;
  resync_trig();
  set_avx2(true);
}

void Plant::set_command(const std::array<double, 4>& u, const std::array<double, 4>& rotor_cmd) {
  u_cmd_ = u;
  for (int i = 0; i < 4; ++i) rotor_cmd_[i] = std::clamp(rotor_cmd[i], 0.0, af_.rotor_max);
  if (!(af_.motor_time_constant > 0.0)) x_.rotor = rotor_cmd_;  // no lag: speeds follow at once
}

PlantState plant_axpy(const PlantState& x, double h, const PlantState& k) {
  PlantState y;
  for (int i = 0; i < 3; ++i) {
    y.euler[i] = x.euler[i] + h * k.euler[i];
    y.rate[i] = x.rate[i] + h * k.rate[i];
    y.pos[i] = x.pos[i] + h * k.pos[i];
    y.vel[i] = x.vel[i] + h * k.vel[i];
  }
  for (int i = 0; i < 4; ++i) y.rotor[i] = x.rotor[i] + h * k.rotor[i];
  return y;
}

std::array<double, 4> Plant::applied_u(const PlantState& x) const {
  if (mode_ == ActuatorMode::Ideal) return u_cmd_;
  std::array<double, 4> w2;
  for (int i = 0; i < 4; ++i) {
    const double w = i == fault_rotor_ ? fault_speed_ : std::clamp(x.rotor[i], af_.rotor_min, af_.rotor_max);
    w2[i] = w * w;
  }
  const double lk = af_.arm * af_.kappa;
  return {lk * (w2[3] - w2[1]) / af_.Ix, lk * (w2[2] - w2[0]) / af_.Iy,
          af_.tau * (w2[1] + w2[3] - w2[0] - w2[2]) / af_.Iz,
          af_.kappa * (w2[0] + w2[1] + w2[2] + w2[3]) / af_.mass};
}

void Plant::store_trig(const double s[3], const double c[3]) {
  for (int i = 0; i < 3; ++i) {
    trig_.s[i] = s[i];
    trig_.c[i] = c[i];
  }
  trig_.at = x_.euler;
}

void Plant::resync_trig() {
  double s[3], c[3];
  for (int i = 0; i < 3; ++i) {
    s[i] = std::sin(x_.euler[i]);
    c[i] = std::cos(x_.euler[i]);
  }
  store_trig(s, c);
  steps_since_sync_ = 0;
}

void Plant::current_trig(double s[3], double c[3]) const {
  const bool valid = trig_valid();
  for (int i = 0; i < 3; ++i) {
    s[i] = valid ? trig_.s[i] : std::sin(x_.euler[i]);
    c[i] = valid ? trig_.c[i] : std::cos(x_.euler[i]);
  }
}

std::array<double, 3> Plant::body_rates() const {
  double s[3], c[3];
  current_trig(s, c);
  const double sf = s[0], cf = c[0], st = s[1], ct = c[1];
  const auto& r = x_.rate;
  return {r[0] - st * r[2], cf * r[1] + sf * ct * r[2], -sf * r[1] + cf * ct * r[2]};
}

std::array<double, 3> Plant::specific_force() const {
  double s[3], c[3];
  current_trig(s, c);
  const double sf = s[0], cf = c[0], st = s[1], ct = c[1], sp = s[2], cp = c[2];
  const double f[3] = {last_accel_[0], last_accel_[1], last_accel_[2] + af_.gravity};
  // Rows of R^T for R = Rz(psi) Ry(theta) Rx(phi).
  return {ct * cp * f[0] + ct * sp * f[1] - st * f[2],
          (sf * st * cp - cf * sp) * f[0] + (sf * st * sp + cf * cp) * f[1] + sf * ct * f[2],
          (cf * st * cp + sf * sp) * f[0] + (cf * st * sp - sf * cp) * f[1] + cf * ct * f[2]};
}

// Corrected Eq.(1) with Eq.(2)'s lumped disturbances added per channel (reference formulation).
PlantState Plant::derivative_reference(const PlantState& x, const Disturbance& d) const {
  const std::array<double, 4> u = applied_u(x);
  const double Ix = af_.Ix, Iy = af_.Iy, Iz = af_.Iz, m = af_.mass;
  const auto& w = x.rate;
  PlantState dx;
  dx.euler = x.rate;
  dx.rate[0] = (Iy - Iz) / Ix * w[1] * w[2] - af_.J_phi / Ix * w[0] + u[0] + d[0];
  dx.rate[1] = (Iz - Ix) / Iy * w[0] * w[2] - af_.J_theta / Iy * w[1] + u[1] + d[1];
  dx.rate[2] = (Ix - Iy) / Iz * w[0] * w[1] - af_.J_psi / Iz * w[2] + u[2] + d[2];
  const double cf = std::cos(x.euler[0]), sf = std::sin(x.euler[0]);
  const double ct = std::cos(x.euler[1]), st = std::sin(x.euler[1]);
  const double cp = std::cos(x.euler[2]), sp = std::sin(x.euler[2]);
  dx.pos = x.vel;
  dx.vel[0] = (cf * st * cp + sf * sp) * u[3] - af_.J_x / m * x.vel[0] + d[3];
  dx.vel[1] = (cf * st * sp - sf * cp) * u[3] - af_.J_y / m * x.vel[1] + d[4];
  dx.vel[2] = cf * ct * u[3] - af_.gravity - af_.J_z / m * x.vel[2] + d[5];
  for (int i = 0; i < 4; ++i) {
    if (mode_ == ActuatorMode::Rotors && af_.motor_time_constant > 0.0)
      dx.rotor[i] = (rotor_cmd_[i] - x.rotor[i]) / af_.motor_time_constant;
    else
      dx.rotor[i] = 0.0;
  }
  return dx;
}

// The kernels below evaluate the same equations as derivative_reference on the stage values of
// one RK4 step.
//
// Rotor speeds and U. The lag ODE W' = (W_cmd - W)/T_m is linear with W_cmd held over the call,
// so RK4 applied to it gives, with e = W - W_cmd at the call's start, the stage values
// W_cmd + c e with c = g_s gr^j (stage s of step j) and g_s, gr computed below by running the
// same RK4 stages on e = 1: the same numbers as the per-stage form up to rounding. Where no
// rotor reaches a speed limit during the call (both W and W_cmd inside [W_min, W_max]; the
// stage speeds lie between them because 0 <= c <= 1), U1..U4, linear in the squared speeds, are
// U = a + c (b + c g) with a, b, g the map of W_cmd^2, 2 W_cmd e and e^2: no per-stage clamp or
// squares (a rotor pinned by a fault enters with its fixed speed and e = 0). Otherwise the stage
// speeds are clamped per stage as in the reference. tests/sil/test_plant.cpp runs both paths.
struct Plant::KernelSetup {
  double h, hh, h6;
  double g2 = 1, g3 = 1, g4 = 1, gr = 1;  // RK4 of the lag on e = 1 (all 1: speeds constant)
  bool lag = false;                       // speeds follow the command (Rotors, T_m > 0)
  bool quad = true;                       // U = a + c (b + c g) at every stage
  double a[4] = {0, 0, 0, 0}, b[4] = {0, 0, 0, 0}, g[4] = {0, 0, 0, 0};
  double lo[4], hi[4];  // per-rotor speed bounds; a faulted rotor is pinned at its fault speed
};

namespace {
// U1..U4 from the squared rotor speeds q (the same operations, lane by lane, as the kernels).
void u_of_squares(const double q[4], const double cu[4], double out[4]) {
  const double x0 = q[0] + q[2], x1 = q[1] + q[3];
  out[0] = cu[0] * (q[3] - q[1]);
  out[1] = cu[1] * (q[2] - q[0]);
  out[2] = cu[2] * (x1 - x0);
  out[3] = cu[3] * (x0 - -x1);
}
}  // namespace

// The step lengths and the lag's RK4 stage fractions depend on h alone: computed once per h.
void Plant::update_step_coefs(double h) {
  StepCoefs& c = coefs_;
  c.h = h;
  c.hh = 0.5 * h;
  c.h6 = h / 6.0;
  const double k1 = -inv_motor_tc_;
  c.g2 = 1.0 + c.hh * k1;
  const double k2 = -inv_motor_tc_ * c.g2;
  c.g3 = 1.0 + c.hh * k2;
  const double k3 = -inv_motor_tc_ * c.g3;
  c.g4 = 1.0 + h * k3;
  const double k4 = -inv_motor_tc_ * c.g4;
  c.gr = 1.0 + c.h6 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  c.in_unit = c.g2 >= 0 && c.g2 <= 1 && c.g3 >= 0 && c.g3 <= 1 && c.g4 >= 0 && c.g4 <= 1 && c.gr >= 0 && c.gr <= 1;
}

Plant::KernelSetup Plant::kernel_setup(double h) {
  if (!(h == coefs_.h)) update_step_coefs(h);
  KernelSetup k;
  k.h = h;
  k.hh = coefs_.hh;
  k.h6 = coefs_.h6;
  for (int i = 0; i < 4; ++i) {
    k.lo[i] = i == fault_rotor_ ? fault_speed_ : af_.rotor_min;
    k.hi[i] = i == fault_rotor_ ? fault_speed_ : af_.rotor_max;
  }
  const double cu[4] = {u_roll_, u_pitch_, u_yaw_, u_thrust_};
  if (mode_ == ActuatorMode::Ideal) {  // U as commanded; rotor speeds frozen (as the reference)
    for (int i = 0; i < 4; ++i) k.a[i] = u_cmd_[i];
    return k;
  }
  k.lag = inv_motor_tc_ > 0.0;
  if (!k.lag) {  // speeds constant over the call (they follow the command at once)
    double q[4];
    for (int i = 0; i < 4; ++i) {
      const double w = std::min(std::max(x_.rotor[i], k.lo[i]), k.hi[i]);
      q[i] = w * w;
    }
    u_of_squares(q, cu, k.a);
    return k;
  }
  k.g2 = coefs_.g2;
  k.g3 = coefs_.g3;
  k.g4 = coefs_.g4;
  k.gr = coefs_.gr;
  k.quad = coefs_.in_unit;
  double q[4], p[4], r[4];
  for (int i = 0; i < 4; ++i) {
    double c = rotor_cmd_[i], e = x_.rotor[i] - rotor_cmd_[i];
    if (i == fault_rotor_) {
      c = fault_speed_;
      e = 0.0;
    } else if (!(std::min(c, x_.rotor[i]) >= k.lo[i] && std::max(c, x_.rotor[i]) <= k.hi[i])) {
      k.quad = false;
    }
    q[i] = c * c;
    p[i] = 2.0 * c * e;
    r[i] = e * e;
  }
  if (k.quad) {
    u_of_squares(q, cu, k.a);
    u_of_squares(p, cu, k.b);
    u_of_squares(r, cu, k.g);
  }
  return k;
}

// One RK4 stage of the SSE2 kernel: its state (R, V, Z, Y and the carried sin/cos s, c, t) and
// its derivative (KR, kr, KV, kv; ZD, YD the derivatives of the Z and Y pairs).
namespace {
struct Stage {
  v2 R, V, Z, Y, s, c, t, ZD, YD;
  double kr, kv;
  v2 KR, KV;
};
}  // namespace

// SSE2 kernel: pairs (phi, theta), (psi, r), (p, q), (x, y), (z, vz), (vx, vy), (W1, W2), (W3, W4).
template <bool kQuad> void Plant::advance_sse2(const KernelSetup& ks, int n, const StageDisturbance* grid) {
  const double h = ks.h, hh = ks.hh, h6 = ks.h6;
  const v2 HH = bc(hh), H = bc(h), H6 = bc(h6), TWO = bc(2.0);
  const v2 GA = {gyro_[0], gyro_[1]}, DR = {damp_rate_[0], damp_rate_[1]}, DV = {damp_vel_[0], damp_vel_[1]};
  const double ga2 = gyro_[2], dr2 = damp_rate_[2], dv2 = damp_vel_[2], g = af_.gravity;
  const v2 CU = {u_roll_, u_pitch_}, CU23 = {u_yaw_, u_thrust_};
  const v2 LO01 = {ks.lo[0], ks.lo[1]}, LO23 = {ks.lo[2], ks.lo[3]};
  const v2 HI01 = {ks.hi[0], ks.hi[1]}, HI23 = {ks.hi[2], ks.hi[3]};
  const v2 WC01 = {rotor_cmd_[0], rotor_cmd_[1]}, WC23 = {rotor_cmd_[2], rotor_cmd_[3]};
  const v2 A01 = load2(ks.a), A23 = load2(ks.a + 2), B01 = load2(ks.b), B23 = load2(ks.b + 2);
  const v2 G01 = load2(ks.g), G23 = load2(ks.g + 2);

  // U at the stage: from c (kQuad) or from the stage rotor speeds, clamped.
  const auto u_quad = [&](double cs, v2& U01, v2& U23) __attribute__((always_inline)) {
    const v2 Cs = bc(cs);
    U01 = A01 + Cs * (B01 + Cs * G01);
    U23 = A23 + Cs * (B23 + Cs * G23);
  };
  const auto u_clamp = [&](v2 W01, v2 W23, v2& U01, v2& U23) __attribute__((always_inline)) {
    const v2 A = clamp2(W01, LO01, HI01), B = clamp2(W23, LO23, HI23);
    const v2 A2 = A * A, B2 = B * B;  // (W1^2, W2^2), (W3^2, W4^2)
    U01 = CU * swp(B2 - A2);          // l kappa (W4^2 - W2^2)/Ix, l kappa (W3^2 - W1^2)/Iy
    const v2 X = A2 + B2;             // (W1^2 + W3^2, W2^2 + W4^2)
    U23 = CU23 * (v2{X[1], X[0]} - v2{X[0], -X[1]});
  };
  // The velocities' derivative (vx', vy') and vz' from the stage's V, vz, U4 and sin/cos.
  const auto accel = [&](v2 V, double vz, double u3, v2 S, v2 C, v2 T, const StageDisturbance& d, v2& KV,
                         double& kvz) __attribute__((always_inline)) {
    const double sf = S[0], st = S[1], cf = C[0], ct = C[1];
    // Third column of R = Rz(psi) Ry(theta) Rx(phi): (cf st cp + sf sp, cf st sp - sf cp, cf ct).
    const v2 Bz = bc(cf * st) * T + bc(sf) * (swp(T) * v2{1.0, -1.0});
    KV = Bz * bc(u3) - DV * V + load2(d.trans);
    kvz = cf * ct * u3 - g - dv2 * vz + d.trans[2];
  };
  // The rates' derivative at stages 2-4 (x + c k, k the previous stage's), expanded as in the
  // AVX2 kernel (rates_next4, the same operations lane by lane): (GA a(R) + (c GA) a(k)) b(R_c)
  // + ((U + d - DR R) - (c DR) k) with a(R) = (q, p, p), b(R_c) = (r_c, r_c, q_c).
  struct RateCoef {
    v2 GA, DR;
    double ga2, dr2;
  };
  const RateCoef cHH = {HH * GA, HH * DR, hh * ga2, hh * dr2}, cH = {H * GA, H * DR, h * ga2, h * dr2};
  v2 GX, DRR;         // GA a(R), DR R for (p', q') at the step's start
  double gx2, drr2;   // the same for r'
  const auto rates_next = [&](const Stage& p, const RateCoef& c, v2 Rc, double rc, v2 U01, double u2,
                              const StageDisturbance& d, v2& KR, double& kr2) __attribute__((always_inline)) {
    KR = (GX + c.GA * swp(p.KR)) * bc(rc) + (((U01 + load2(d.rot)) - DRR) - c.DR * p.KR);
    kr2 = (gx2 + c.ga2 * p.KR[0]) * Rc[1] + (((u2 + d.rot[2]) - drr2) - c.dr2 * p.kr);
  };
  // k = f(stage values, U, sin/cos of the stage angles, d): KR = (p', q') of R = (p, q),
  // kr2 = r', KV = (vx', vy'), kvz = vz'. The rates' part at the step's start only (below).
  const auto deriv = [&](v2 R, double r2, v2 V, double vz, v2 U01, v2 U23, v2 S, v2 C, v2 T,
                         const StageDisturbance& d, v2& KR, double& kr2, v2& KV,
                         double& kvz) __attribute__((always_inline)) {
    const double u2 = U23[0], u3 = U23[1];
    // The inputs U + d are summed first (off the rates' dependency chain).
    KR = GA * swp(R) * bc(r2) - DR * R + (U01 + load2(d.rot));
    kr2 = ga2 * R[0] * R[1] - dr2 * r2 + (u2 + d.rot[2]);
    accel(V, vz, u3, S, C, T, d, KV, kvz);
  };

  // State in pairs. E = (phi, theta), Z = (psi, r), R = (p, q) [Euler rates], P = (x, y),
  // Y = (z, vz), V = (vx, vy); the derivative of Z is (r, r'), of Y (vz, vz').
  v2 E = load2(x_.euler.data()), Z = {x_.euler[2], x_.rate[2]}, R = load2(x_.rate.data());
  v2 P = load2(x_.pos.data()), Y = {x_.pos[2], x_.vel[2]}, V = load2(x_.vel.data());
  v2 W01 = load2(x_.rotor.data()), W23 = load2(x_.rotor.data() + 2);
  const v2 EW01c = W01 - WC01, EW23c = W23 - WC23;  // e at the call's start (kQuad)
  v2 S = load2(trig_.s), C = load2(trig_.c), T = {trig_.c[2], trig_.s[2]};
  double cj = 1.0;  // gr^j
  int since_sync = steps_since_sync_;

  // One RK4 stage from the previous one: the state x + coef k_prev, sin/cos as RK4 stage values
  // of the carried states, (S, C)' = (C, -S) rate (taken at the previous stage), U at the stage
  // time (lag fraction `lag`) and the derivative there. The step's start values (R, V, Z, Y, S, C, T,
  // the rotor command) are the loop's, by reference.
  const auto next_stage = [&](const Stage& p, v2 coef, const RateCoef& rc, double lag, v2 ew01, v2 ew23,
                              const StageDisturbance& d) __attribute__((always_inline)) {
    Stage q;
    q.R = R + coef * p.KR;
    q.V = V + coef * p.KV;
    const v2 Zq = Z + coef * p.ZD, Yq = Y + coef * p.YD;
    q.s = S + coef * (p.c * p.R);
    q.c = C - coef * (p.s * p.R);
    q.t = T + coef * (swp(p.t) * v2{-p.Z[1], p.Z[1]});
    q.Z = Zq;
    q.Y = Yq;
    v2 U01, U23;
    if constexpr (kQuad) u_quad(lag * cj, U01, U23);
    else u_clamp(WC01 + bc(lag) * ew01, WC23 + bc(lag) * ew23, U01, U23);
    rates_next(p, rc, q.R, Zq[1], U01, U23[0], d, q.KR, q.kr);
    accel(q.V, Yq[1], U23[1], q.s, q.c, q.t, d, q.KV, q.kv);
    q.ZD = v2{Zq[1], q.kr};
    q.YD = v2{Yq[1], q.kv};
    return q;
  };

  for (int j = 0; j < n; ++j, grid += 2) {
    if (since_sync >= kTrigResyncSteps) {
      S = v2{std::sin(E[0]), std::sin(E[1])};
      C = v2{std::cos(E[0]), std::cos(E[1])};
      T = v2{std::cos(Z[0]), std::sin(Z[0])};
      since_sync = 0;
    }
    ++since_sync;
    const v2 EW01 = W01 - WC01, EW23 = W23 - WC23;
    // Stage 1: the step's start.
    Stage s1{R, V, Z, Y, S, C, T, {}, {}, 0.0, 0.0, {}, {}};
    v2 U01, U23;
    if constexpr (kQuad) u_quad(cj, U01, U23); else u_clamp(W01, W23, U01, U23);
    deriv(R, Z[1], V, Y[1], U01, U23, S, C, T, grid[0], s1.KR, s1.kr, s1.KV, s1.kv);
    if (j == n - 1) last_accel_ = {s1.KV[0], s1.KV[1], s1.kv};
    s1.ZD = v2{Z[1], s1.kr};
    s1.YD = v2{Y[1], s1.kv};
    // Stages 2, 3 (x + h/2 k1, x + h/2 k2) and 4 (x + h k3).
    GX = GA * swp(R);
    DRR = DR * R;
    gx2 = ga2 * R[0];
    drr2 = dr2 * Z[1];
    const Stage s2 = next_stage(s1, HH, cHH, ks.g2, EW01, EW23, grid[1]);
    const Stage s3 = next_stage(s2, HH, cHH, ks.g3, EW01, EW23, grid[1]);
    const Stage s4 = next_stage(s3, H, cH, ks.g4, EW01, EW23, grid[2]);
    // x + h/6 ((k1 + 2 k2) + 2 k3 + k4), summed in the reference's order.
    const auto rk4 = [&](v2 x, v2 k1, v2 k2, v2 k3, v2 k4) { return x + H6 * (k1 + TWO * k2 + TWO * k3 + k4); };
    const v2 En = rk4(E, s1.R, s2.R, s3.R, s4.R);
    const v2 Zn = rk4(Z, s1.ZD, s2.ZD, s3.ZD, s4.ZD);
    P = rk4(P, s1.V, s2.V, s3.V, s4.V);
    Y = rk4(Y, s1.YD, s2.YD, s3.YD, s4.YD);
    R = rk4(R, s1.KR, s2.KR, s3.KR, s4.KR);
    V = rk4(V, s1.KV, s2.KV, s3.KV, s4.KV);
    rotate2(S, C, En - E, S, C);
    T = rotate1(T, Zn[0] - Z[0]);
    E = En;
    Z = Zn;
    cj *= ks.gr;
    if (!kQuad && ks.lag) {
      W01 = WC01 + bc(ks.gr) * EW01;
      W23 = WC23 + bc(ks.gr) * EW23;
    }
  }
  if (kQuad && ks.lag) {
    W01 = WC01 + bc(cj) * EW01c;
    W23 = WC23 + bc(cj) * EW23c;
  }

  steps_since_sync_ = since_sync;
  x_.euler = {E[0], E[1], Z[0]};
  x_.rate = {R[0], R[1], Z[1]};
  x_.pos = {P[0], P[1], Y[0]};
  x_.vel = {V[0], V[1], Y[1]};
  x_.rotor = {W01[0], W01[1], W23[0], W23[1]};
  const double s[3] = {S[0], S[1], T[1]}, c[3] = {C[0], C[1], T[0]};
  store_trig(s, c);
}

#if QC_PLANT_AVX2
// The same kernel on four lanes (AVX2, no FMA: the same IEEE operations lane by lane as the SSE2
// kernel, so both give identical results), selected at run time where the CPU has AVX2
// (Plant::set_avx2). Lanes: E = (phi, theta, psi, 0), R = (p, q, r, 0) [Euler rates],
// P = (x, y, z, 0), V = (vx, vy, vz, 0), W = (W1, W2, W3, W4), S = sin(E) with lane 3 = 0,
// C = cos(E) with lane 3 = 1 (lanes 3 of E, R, P, V, S stay 0 and of C 1).
namespace {
using v4 = double __attribute__((vector_size(32)));
using v4i = long long __attribute__((vector_size(32)));
#define QC_AVX2_INLINE __attribute__((target("avx2"), always_inline)) inline

struct Avx2Consts {
  v4 GA, DR, DV, CU, LO, HI, G;
};

QC_AVX2_INLINE v4 bc4(double a) { return v4{a, a, a, a}; }
QC_AVX2_INLINE v4 mask3(v4 a) { return (v4)((v4i)a & v4i{-1, -1, -1, 0}); }

QC_AVX2_INLINE v4 u_clamp4(const Avx2Consts& k, v4 W) {
  const v4 Wl = _mm256_min_pd(_mm256_max_pd(W, k.LO), k.HI);
  const v4 Q = Wl * Wl;                                                      // W_i^2
  const v4 X = Q + __builtin_shufflevector(Q, Q, 2, 3, 0, 1);                // (W1^2+W3^2, W2^2+W4^2, ..)
  const v4 A = __builtin_shufflevector(Q, X, 3, 2, 5, 4);                    // (W4^2, W3^2, X2, X1)
  const v4 B = __builtin_shufflevector(Q, X, 1, 0, 4, 5) * v4{1, 1, 1, -1};  // (W2^2, W1^2, X1, -X2)
  return k.CU * (A - B);
}

QC_AVX2_INLINE v4 u_quad4(v4 A, v4 B, v4 G, v4 Cs) { return A + Cs * (B + Cs * G); }

// k for the rates: (a1 q r, a3 p r, a5 p q) - (a2 p, a4 q, a6 r) + (U + d), the inputs summed
// first (off the rates' dependency chain) with lane 3 cleared (it holds U4).
QC_AVX2_INLINE v4 gyro_a(v4 R) { return __builtin_shufflevector(R, R, 1, 0, 0, 3); }  // (q, p, p, 0)
QC_AVX2_INLINE v4 gyro_b(v4 R) { return __builtin_shufflevector(R, R, 2, 2, 1, 3); }  // (r, r, q, 0)
QC_AVX2_INLINE v4 rates4(const Avx2Consts& k, v4 R, v4 U, const StageDisturbance& d) {
  return k.GA * gyro_a(R) * gyro_b(R) - k.DR * R + mask3(U + _mm256_load_pd(d.rot));
}

// The same at stages 2-4, R_c = R + c K (K the previous stage's k), expanded so that the terms of
// the step's start R are off the stage-to-stage dependency chain:
// (GA a(R) + (c GA) a(K)) b(R_c) + ((U + d - DR R) - (c DR) K).
struct RateStep4 {
  v4 GX, DRR;  // GA a(R), DR R
};
struct RateCoef4 {
  v4 GA, DR;  // c GA, c DR
};
QC_AVX2_INLINE v4 rates_next4(const RateStep4& s, const RateCoef4& c, v4 K, v4 Rc, v4 U, const StageDisturbance& d) {
  const v4 M = mask3(U + _mm256_load_pd(d.rot)) - s.DRR;
  return (s.GX + c.GA * gyro_a(K)) * gyro_b(Rc) + (M - c.DR * K);
}

// k for the velocities.
QC_AVX2_INLINE v4 accel4(const Avx2Consts& k, v4 V, v4 U, v4 S, v4 C, const StageDisturbance& d) {
  // Third column of Rz(psi) Ry(theta) Rx(phi): (cf st cp + sf sp, cf st sp - sf cp, cf ct, 0).
  const v4 X1 = __builtin_shufflevector(S, C, 1, 1, 5, 3);  // (st, st, ct, 0)
  const v4 X2 = __builtin_shufflevector(C, S, 2, 6, 3, 3);  // (cp, sp, 1, 1)
  const v4 X3 = __builtin_shufflevector(S, C, 2, 6, 3, 3);  // (sp, cp, 0, 0)
  const v4 Bz = bc4(C[0]) * X1 * X2 + (bc4(S[0]) * v4{1, -1, 0, 0}) * X3;
  return Bz * __builtin_shufflevector(U, U, 3, 3, 3, 3) - k.G - k.DV * V + _mm256_load_pd(d.trans);
}

QC_AVX2_INLINE void rotate4(v4& S, v4& C, v4 D) {
  v4 sd, cd;
  const v4 ad = (v4)((v4i)D & v4i{0x7fffffffffffffff, 0x7fffffffffffffff, 0x7fffffffffffffff, 0x7fffffffffffffff});
  if (_mm256_movemask_pd(_mm256_cmp_pd(ad, bc4(kSmall), _CMP_NLE_UQ)) == 0) {
    const v4 D2 = D * D;
    sd = D - D * D2 * bc4(1.0 / 6.0);
    cd = bc4(1.0) - D2 * (bc4(0.5) - D2 * bc4(1.0 / 24.0));
  } else {
    double sv[4], cv[4];
    for (int i = 0; i < 4; ++i) sincos_increment(D[i], sv[i], cv[i]);
    sd = v4{sv[0], sv[1], sv[2], sv[3]};
    cd = v4{cv[0], cv[1], cv[2], cv[3]};
  }
  const v4 So = S * cd + C * sd;
  C = C * cd - S * sd;
  S = So;
}
}  // namespace

template <bool kQuad> QC_AVX2_INLINE void Plant::advance4(const KernelSetup& ks, int n, const StageDisturbance* grid) {
  const v4 HH = bc4(ks.hh), H = bc4(ks.h), H6 = bc4(ks.h6), TWO = bc4(2.0);
  Avx2Consts k;
  k.GA = v4{gyro_[0], gyro_[1], gyro_[2], 0};
  k.DR = v4{damp_rate_[0], damp_rate_[1], damp_rate_[2], 0};
  k.DV = v4{damp_vel_[0], damp_vel_[1], damp_vel_[2], 0};
  k.CU = v4{u_roll_, u_pitch_, u_yaw_, u_thrust_};
  k.LO = v4{ks.lo[0], ks.lo[1], ks.lo[2], ks.lo[3]};
  k.HI = v4{ks.hi[0], ks.hi[1], ks.hi[2], ks.hi[3]};
  k.G = v4{0, 0, af_.gravity, 0};
  const v4 WC = {rotor_cmd_[0], rotor_cmd_[1], rotor_cmd_[2], rotor_cmd_[3]};
  const v4 A = {ks.a[0], ks.a[1], ks.a[2], ks.a[3]}, B = {ks.b[0], ks.b[1], ks.b[2], ks.b[3]};
  const v4 G = {ks.g[0], ks.g[1], ks.g[2], ks.g[3]};
  const RateCoef4 cHH = {HH * k.GA, HH * k.DR}, cH = {H * k.GA, H * k.DR};

  v4 E = {x_.euler[0], x_.euler[1], x_.euler[2], 0}, R = {x_.rate[0], x_.rate[1], x_.rate[2], 0};
  v4 P = {x_.pos[0], x_.pos[1], x_.pos[2], 0}, V = {x_.vel[0], x_.vel[1], x_.vel[2], 0};
  v4 W = {x_.rotor[0], x_.rotor[1], x_.rotor[2], x_.rotor[3]};
  const v4 EWc = W - WC;
  v4 S = {trig_.s[0], trig_.s[1], trig_.s[2], 0}, C = {trig_.c[0], trig_.c[1], trig_.c[2], 1};
  // gr^j and the stage fractions as vectors (the same products as the scalar kernel's, lane by lane).
  v4 CJ = bc4(1.0);
  const v4 G2 = bc4(ks.g2), G3 = bc4(ks.g3), G4 = bc4(ks.g4), GR = bc4(ks.gr);
  int since_sync = steps_since_sync_;

  for (int j = 0; j < n; ++j, grid += 2) {
    if (since_sync >= kTrigResyncSteps) {
      S = v4{std::sin(E[0]), std::sin(E[1]), std::sin(E[2]), 0};
      C = v4{std::cos(E[0]), std::cos(E[1]), std::cos(E[2]), 1};
      since_sync = 0;
    }
    ++since_sync;
    const v4 EW = W - WC;
    // Stage 1: the step's start.
    const v4 U1 = kQuad ? u_quad4(A, B, G, CJ) : u_clamp4(k, W);
    const v4 KR1 = rates4(k, R, U1, grid[0]), KV1 = accel4(k, V, U1, S, C, grid[0]);
    if (j == n - 1) last_accel_ = {KV1[0], KV1[1], KV1[2]};
    const RateStep4 rs = {k.GA * gyro_a(R), k.DR * R};
    // Stage 2: x + h/2 k1; sin/cos as RK4 stage values of the carried states, (S, C)' = (C, -S) R.
    const v4 R2 = R + HH * KR1, V2 = V + HH * KV1;
    const v4 S2 = S + HH * (C * R), C2 = C - HH * (S * R);
    const v4 U2 = kQuad ? u_quad4(A, B, G, G2 * CJ) : u_clamp4(k, WC + G2 * EW);
    const v4 KR2 = rates_next4(rs, cHH, KR1, R2, U2, grid[1]), KV2 = accel4(k, V2, U2, S2, C2, grid[1]);
    // Stage 3: x + h/2 k2.
    const v4 R3 = R + HH * KR2, V3 = V + HH * KV2;
    const v4 S3 = S + HH * (C2 * R2), C3 = C - HH * (S2 * R2);
    const v4 U3 = kQuad ? u_quad4(A, B, G, G3 * CJ) : u_clamp4(k, WC + G3 * EW);
    const v4 KR3 = rates_next4(rs, cHH, KR2, R3, U3, grid[1]), KV3 = accel4(k, V3, U3, S3, C3, grid[1]);
    // Stage 4: x + h k3.
    const v4 R4 = R + H * KR3, V4 = V + H * KV3;
    const v4 S4 = S + H * (C3 * R3), C4 = C - H * (S3 * R3);
    const v4 U4 = kQuad ? u_quad4(A, B, G, G4 * CJ) : u_clamp4(k, WC + G4 * EW);
    const v4 KR4 = rates_next4(rs, cH, KR3, R4, U4, grid[2]), KV4 = accel4(k, V4, U4, S4, C4, grid[2]);
    // x + h/6 ((k1 + 2 k2) + 2 k3 + k4), summed in the reference's order.
    const v4 En = E + H6 * (R + TWO * R2 + TWO * R3 + R4);
    P = P + H6 * (V + TWO * V2 + TWO * V3 + V4);
    R = R + H6 * (KR1 + TWO * KR2 + TWO * KR3 + KR4);
    V = V + H6 * (KV1 + TWO * KV2 + TWO * KV3 + KV4);
    rotate4(S, C, En - E);
    E = En;
    CJ = CJ * GR;
    if (!kQuad && ks.lag) W = WC + GR * EW;
  }
  if (kQuad && ks.lag) W = WC + CJ * EWc;

  steps_since_sync_ = since_sync;
  x_.euler = {E[0], E[1], E[2]};
  x_.rate = {R[0], R[1], R[2]};
  x_.pos = {P[0], P[1], P[2]};
  x_.vel = {V[0], V[1], V[2]};
  x_.rotor = {W[0], W[1], W[2], W[3]};
  const double s[3] = {S[0], S[1], S[2]}, c[3] = {C[0], C[1], C[2]};
  store_trig(s, c);
}

// The four-lane kernel compiled twice: for AVX2 (16 vector registers) and, where the CPU has
// AVX-512VL, with its 32 registers (the same 256-bit operations, far fewer spills to the stack).
template <bool kQuad>
__attribute__((target("avx2"))) void Plant::advance_avx2(const KernelSetup& ks, int n, const StageDisturbance* grid) {
  advance4<kQuad>(ks, n, grid);
}
template <bool kQuad>
__attribute__((target("avx2,avx512f,avx512vl"))) void Plant::advance_avx512vl(const KernelSetup& ks, int n,
                                                                             const StageDisturbance* grid) {
  advance4<kQuad>(ks, n, grid);
}
#endif  // QC_PLANT_AVX2

void Plant::advance(double h, int n, const StageDisturbance* grid) {
  if (n <= 0) return;
  if (!trig_valid()) resync_trig();
  const KernelSetup ks = kernel_setup(h);
#if QC_PLANT_AVX2
  if (avx512vl_) {
    if (ks.quad)
      advance_avx512vl<true>(ks, n, grid);
    else
      advance_avx512vl<false>(ks, n, grid);
    return;
  }
  if (avx2_) {
    if (ks.quad)
      advance_avx2<true>(ks, n, grid);
    else
      advance_avx2<false>(ks, n, grid);
    return;
  }
#endif
  if (ks.quad)
    advance_sse2<true>(ks, n, grid);
  else
    advance_sse2<false>(ks, n, grid);
}

bool Plant::set_avx2(bool on) {
#if QC_PLANT_AVX2
  avx2_ = on && __builtin_cpu_supports("avx2");
  avx512vl_ = avx2_ && wide_registers_ && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl");
#else
  (void)on;
#endif
  return avx2_;
}

}  // namespace qc::sim

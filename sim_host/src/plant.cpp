#include "qc/sim/plant.hpp"

#include <algorithm>
#include <cmath>

namespace qc::sim {
namespace {

// sin(a + d), cos(a + d) from sin a, cos a and a small increment d (an RK4 stage offset or the
// step's increment: h times an Euler rate). Taylor series of sin d, cos d; truncation error
// (absolute, on a result of magnitude <= 1): |d| <= 1e-3: d^5/120 <= 8.4e-18 (sin), d^6/720 <=
// 1.4e-21 (cos); |d| <= 0.05: d^9/9! <= 5.4e-18, d^10/10! <= 2.7e-20; beyond: libm. Each is far
// below the 1.1e-16 rounding unit of the result; the angle-addition step itself adds ~2 ulp.
[[gnu::always_inline]] inline void rotate(double s, double c, double d, double& so, double& co) {
  const double d2 = d * d;
  double sd, cd;
  if (std::fabs(d) <= 1e-3) {
    sd = d - d * d2 * (1.0 / 6.0);
    cd = 1.0 - d2 * (0.5 - d2 * (1.0 / 24.0));
  } else if (std::fabs(d) <= 0.05) {
    sd = d - d * d2 * (1.0 / 6.0 - d2 * (1.0 / 120.0 - d2 * (1.0 / 5040.0)));
    cd = 1.0 - d2 * (0.5 - d2 * (1.0 / 24.0 - d2 * (1.0 / 720.0 - d2 * (1.0 / 40320.0))));
  } else {
    sd = std::sin(d);
    cd = std::cos(d);
  }
  so = s * cd + c * sd;
  co = c * cd - s * sd;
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

void Plant::resync_trig() {
  for (int i = 0; i < 3; ++i) {
    trig_.s[i] = std::sin(x_.euler[i]);
    trig_.c[i] = std::cos(x_.euler[i]);
  }
  trig_.at = x_.euler;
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

// The same equations as derivative_reference, evaluated on the stage values of one RK4 step.
// kRotors: U from the rotor speeds (else the commanded U); kLag: rotor speeds follow the
// command through the first-order lag (else they are constant over the step).
//
// The lag ODE W' = (W_cmd - W)/T_m is linear with W_cmd held over the call, so RK4 applied to it
// gives, with e = W - W_cmd at the step's start, the stage values W_cmd + g_s e and the new
// W_cmd + R e, with g_s and R computed below by running the same RK4 stages on e = 1: the same
// numbers as the per-stage form up to rounding.
template <bool kLag, bool kRotors> void Plant::advance_impl(double h, int n, const Disturbance* grid) {
  if (!trig_valid()) resync_trig();
  const double hh = 0.5 * h, h6 = h / 6.0;
  const double g = af_.gravity;
  // Per-rotor speed bounds; a faulted rotor is pinned at its fault speed.
  double lo[4], hi[4];
  for (int i = 0; i < 4; ++i) {
    lo[i] = i == fault_rotor_ ? fault_speed_ : af_.rotor_min;
    hi[i] = i == fault_rotor_ ? fault_speed_ : af_.rotor_max;
  }
  double g2 = 1, g3 = 1, g4 = 1, gr = 1;
  if constexpr (kLag) {
    const double k1 = -inv_motor_tc_;
    g2 = 1.0 + hh * k1;
    const double k2 = -inv_motor_tc_ * g2;
    g3 = 1.0 + hh * k2;
    const double k3 = -inv_motor_tc_ * g3;
    g4 = 1.0 + h * k3;
    const double k4 = -inv_motor_tc_ * g4;
    gr = 1.0 + h6 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  const double wc[4] = {rotor_cmd_[0], rotor_cmd_[1], rotor_cmd_[2], rotor_cmd_[3]};
  const double ucmd[4] = {u_cmd_[0], u_cmd_[1], u_cmd_[2], u_cmd_[3]};
  const double ga[3] = {gyro_[0], gyro_[1], gyro_[2]};
  const double dr[3] = {damp_rate_[0], damp_rate_[1], damp_rate_[2]};
  const double dv[3] = {damp_vel_[0], damp_vel_[1], damp_vel_[2]};
  const double cu[4] = {u_roll_, u_pitch_, u_yaw_, u_thrust_};

  // k = f(r, v, rotor speeds w, sin/cos of the stage angles, d): kr (Euler accelerations), kv.
  const auto deriv = [&](const double* r, const double* v, const double* w, const double* s,
                         const double* c, const Disturbance& d, double* kr,
                         double* kv) __attribute__((always_inline)) {
    double u[4];
    if constexpr (kRotors) {
      double w2[4];
      for (int i = 0; i < 4; ++i) {
        const double wl = std::min(std::max(w[i], lo[i]), hi[i]);
        w2[i] = wl * wl;
      }
      u[0] = cu[0] * (w2[3] - w2[1]);
      u[1] = cu[1] * (w2[2] - w2[0]);
      u[2] = cu[2] * (w2[1] + w2[3] - w2[0] - w2[2]);
      u[3] = cu[3] * (w2[0] + w2[1] + w2[2] + w2[3]);
    } else {
      for (int i = 0; i < 4; ++i) u[i] = ucmd[i];
    }
    kr[0] = ga[0] * r[1] * r[2] - dr[0] * r[0] + u[0] + d[0];
    kr[1] = ga[1] * r[0] * r[2] - dr[1] * r[1] + u[1] + d[1];
    kr[2] = ga[2] * r[0] * r[1] - dr[2] * r[2] + u[2] + d[2];
    const double sf = s[0], cf = c[0], st = s[1], ct = c[1], sp = s[2], cp = c[2];
    const double cfst = cf * st;
    kv[0] = (cfst * cp + sf * sp) * u[3] - dv[0] * v[0] + d[3];
    kv[1] = (cfst * sp - sf * cp) * u[3] - dv[1] * v[1] + d[4];
    kv[2] = cf * ct * u[3] - g - dv[2] * v[2] + d[5];
  };

  double e[3], r[3], p[3], v[3], w[4], S[3], C[3];
  for (int i = 0; i < 3; ++i) {
    e[i] = x_.euler[i];
    r[i] = x_.rate[i];
    p[i] = x_.pos[i];
    v[i] = x_.vel[i];
    S[i] = trig_.s[i];
    C[i] = trig_.c[i];
  }
  for (int i = 0; i < 4; ++i) w[i] = x_.rotor[i];

  for (int j = 0; j < n; ++j, grid += 2) {
    if (steps_since_sync_ >= kTrigResyncSteps) {
      for (int i = 0; i < 3; ++i) {
        S[i] = std::sin(e[i]);
        C[i] = std::cos(e[i]);
      }
      steps_since_sync_ = 0;
    }
    ++steps_since_sync_;
    double kr1[3], kv1[3], kr2[3], kv2[3], kr3[3], kv3[3], kr4[3], kv4[3];
    double r2[3], v2[3], r3[3], v3[3], r4[3], v4[3];
    double ws[4], s[3], c[3];
    double ew[4];
    for (int i = 0; i < 4; ++i) ew[i] = kLag ? w[i] - wc[i] : 0.0;
    // Stage 1: the step's start.
    deriv(r, v, w, S, C, grid[0], kr1, kv1);
    for (int i = 0; i < 3; ++i) last_accel_[i] = kv1[i];
    // Stage 2: x + h/2 k1 (the angles' derivative is the Euler rate itself).
    for (int i = 0; i < 3; ++i) {
      r2[i] = r[i] + hh * kr1[i];
      v2[i] = v[i] + hh * kv1[i];
      rotate(S[i], C[i], hh * r[i], s[i], c[i]);
    }
    for (int i = 0; i < 4; ++i) ws[i] = kLag ? wc[i] + g2 * ew[i] : w[i];
    deriv(r2, v2, ws, s, c, grid[1], kr2, kv2);
    // Stage 3: x + h/2 k2.
    for (int i = 0; i < 3; ++i) {
      r3[i] = r[i] + hh * kr2[i];
      v3[i] = v[i] + hh * kv2[i];
      rotate(S[i], C[i], hh * r2[i], s[i], c[i]);
    }
    for (int i = 0; i < 4; ++i) ws[i] = kLag ? wc[i] + g3 * ew[i] : w[i];
    deriv(r3, v3, ws, s, c, grid[1], kr3, kv3);
    // Stage 4: x + h k3.
    for (int i = 0; i < 3; ++i) {
      r4[i] = r[i] + h * kr3[i];
      v4[i] = v[i] + h * kv3[i];
      rotate(S[i], C[i], h * r3[i], s[i], c[i]);
    }
    for (int i = 0; i < 4; ++i) ws[i] = kLag ? wc[i] + g4 * ew[i] : w[i];
    deriv(r4, v4, ws, s, c, grid[2], kr4, kv4);
    // x + h/6 ((k1 + 2 k2) + 2 k3 + k4), summed in the reference's order.
    for (int i = 0; i < 3; ++i) {
      const double en = e[i] + h6 * (r[i] + 2.0 * r2[i] + 2.0 * r3[i] + r4[i]);
      p[i] = p[i] + h6 * (v[i] + 2.0 * v2[i] + 2.0 * v3[i] + v4[i]);
      r[i] = r[i] + h6 * (kr1[i] + 2.0 * kr2[i] + 2.0 * kr3[i] + kr4[i]);
      v[i] = v[i] + h6 * (kv1[i] + 2.0 * kv2[i] + 2.0 * kv3[i] + kv4[i]);
      rotate(S[i], C[i], en - e[i], S[i], C[i]);
      e[i] = en;
    }
    if constexpr (kLag)
      for (int i = 0; i < 4; ++i) w[i] = wc[i] + gr * ew[i];
  }

  for (int i = 0; i < 3; ++i) {
    x_.euler[i] = e[i];
    x_.rate[i] = r[i];
    x_.pos[i] = p[i];
    x_.vel[i] = v[i];
    trig_.s[i] = S[i];
    trig_.c[i] = C[i];
  }
  for (int i = 0; i < 4; ++i) x_.rotor[i] = w[i];
  trig_.at = x_.euler;
}

void Plant::advance(double h, int n, const Disturbance* grid) {
  const bool rotors = mode_ == ActuatorMode::Rotors;
  if (rotors && inv_motor_tc_ > 0.0)
    advance_impl<true, true>(h, n, grid);
  else if (rotors)
    advance_impl<false, true>(h, n, grid);
  else
    advance_impl<false, false>(h, n, grid);
}

}  // namespace qc::sim

// Classic sliding-mode control (baseline, the paper's ref. [23]), attitude and position.
//
// Form implemented: Liu Jinkun's linear-surface SMC ("Sliding mode control design and MATLAB
// simulation", quadrotor example), as written in seed-notes Sec. 3, for each channel of
// xddot = f(X2) + U + d with e = x - x_d (the same sign convention as the NFTSMC laws):
//   s = c e + edot
//   U = xddot_d - f(X2) - c edot - eta sat(s / phi) - k s - d_hat
// so that sdot = -k s - eta sat(s/phi) + (d - d_hat). sat(s/phi) replaces sgn(s) (Remark 3).
// Attitude: f(X2) is Eq.(2)'s drift (a1 thetadot psidot - a2 phidot, ...); position: f(X2) =
// -a7 xdot, ..., -g - a9 zdot, so U_z carries + g + a9 zdot as in seed-notes. d_hat = 0 for the
// plain baseline (no NDO); the smc+ndo variant passes the Eq.(3) estimate.
// The guards are the NFTSMC laws' ones: the same |e| clamp (position) and output limits.
#pragma once
#include <cmath>

#include "qc/core/attitude_nftsmc.hpp"
#include "qc/core/math.hpp"
#include "qc/core/position_nftsmc.hpp"
#include "qc/core/types.hpp"

namespace qc {

template <class T> struct SmcGains {
  Vec3<T> c = Vec3<T>::Constant(T(5));    // surface slope [1/s]
  Vec3<T> k = Vec3<T>::Constant(T(5));    // proportional reaching gain [1/s]
  Vec3<T> eta = Vec3<T>::Constant(T(0.1));  // switching gain (Liu: 0.1)
  T boundary_layer = T(0.1);             // phi in sat(s/phi), Remark 3
};

// c = k = w: the linear part (inside the boundary layer, eta/phi small) has a double pole at -w.
template <class T> SmcGains<T> smc_gains_for_bandwidth(T w, T eta, T phi) {
  SmcGains<T> g;
  g.c = Vec3<T>::Constant(w);
  g.k = Vec3<T>::Constant(w);
  g.eta = Vec3<T>::Constant(eta);
  g.boundary_layer = phi;
  return g;
}

template <class T> struct SmcAttitudeParams {
  SmcGains<T> gains{};
  T output_limit = T(1e4);  // |U1..U3| [rad/s^2], = AttitudeNftsmcParams::output_limit
};

template <class T> struct SmcPositionParams {
  SmcGains<T> gains{};
  T e_limit = T(50);        // |eps| clamp, = PositionNftsmcParams::eps_limit
  T edot_limit = T(50);     // |epsdot| clamp, = PositionNftsmcParams::epsdot_limit
  Vec3<T> output_limit = Vec3<T>(T(50), T(50), T(80));  // = PositionNftsmcParams::output_limit
};

// One channel of the classic SMC law (see the file comment). Writes s to *s_out if given; the
// result is finite and within +-limit.
template <class T>
T smc_channel(T c, T k, T eta, T phi, T e, T edot, T drift, T ref_acc, T d_hat, T limit,
              T* s_out = nullptr) {
  const T s = c * e + edot;
  if (s_out) *s_out = s;
  const T u = ref_acc - drift - c * edot - eta * sat(s, phi) - k * s - d_hat;
  return finite_clamp(u, limit);
}

// Attitude SMC, all three channels (yaw error wrapped to [-pi, pi)).
template <class T>
AttitudeLawOutput<T> attitude_smc(const SmcAttitudeParams<T>& p, const Vec3<T>& angle,
                                  const Vec3<T>& rate, const AttitudeReference<T>& ref,
                                  const Vec3<T>& drift, const Vec3<T>& d_hat) {
  AttitudeLawOutput<T> out;
  const SmcGains<T>& g = p.gains;
  for (int i = 0; i < 3; ++i) {
    const T e = attitude_angle_error<T>(angle, ref.angle, i);
    const T edot = rate(i) - ref.rate(i);
    out.e(i) = e;
    out.edot(i) = edot;
    out.u(i) = smc_channel(g.c(i), g.k(i), g.eta(i), g.boundary_layer, e, edot, drift(i), ref.acc(i),
                           d_hat(i), p.output_limit, &out.s(i));
    out.limited = out.limited || !(std::fabs(out.u(i)) < p.output_limit);
  }
  return out;
}

// Position SMC, x, y, z (U_z includes g through the drift term).
template <class T>
PositionLawOutput<T> position_smc(const SmcPositionParams<T>& p, const Vec3<T>& pos,
                                  const Vec3<T>& vel, const Reference<T>& ref, const Vec3<T>& drift,
                                  const Vec3<T>& d_hat) {
  PositionLawOutput<T> out;
  const SmcGains<T>& g = p.gains;
  for (int i = 0; i < 3; ++i) {
    const AxisError<T> err = position_axis_error(pos, vel, ref, i, p.e_limit, p.edot_limit);
    const T e = err.e, edot = err.edot;
    out.e(i) = e;
    out.edot(i) = edot;
    out.u(i) = smc_channel(g.c(i), g.k(i), g.eta(i), g.boundary_layer, e, edot, drift(i), ref.acc(i),
                           d_hat(i), p.output_limit(i), &out.s(i));
    out.limited = out.limited || !(std::fabs(out.u(i)) < p.output_limit(i));
  }
  return out;
}

}  // namespace qc

// Attitude NFTSMC, Eq.(11) and Eq.(13)-(15), with the singularity guard of seed-notes Sec. 4.
#pragma once
#include <algorithm>
#include <cmath>

#include "qc/core/math.hpp"
#include "qc/core/reaching_law.hpp"
#include "qc/core/types.hpp"

namespace qc {

template <class T> struct AttitudeNftsmcParams {
  Vec3<T> lambda = Vec3<T>::Constant(T(1e-4));  // Sec. 4.1
  T gamma = T(1.1);                             // 1 < gamma < 2
  Vec3<T> rho = Vec3<T>::Constant(T(5));        // rho1..rho3 (erratum: "rho2 = rho2")
  ReachingLawParams<T> reach{};
  // Guard (deviation): |edot|^(1-gamma) -> max(|edot|, edot_floor)^(1-gamma). Eq.(13) as printed
  // is infinite at edot = 0 with s != 0 (seed-notes 2.1). Smaller is closer to the paper.
  T edot_floor = T(1e-3);
  T s_limit = T(1e3);     // |s| bound fed to the reaching law (keeps |s|^alpha finite)
  T output_limit = T(1e4);  // |U1..U3| bound [rad/s^2]
};

template <class T> struct AttitudeLawOutput {
  Vec3<T> u = Vec3<T>::Zero();  // U1..U3 [rad/s^2]
  Vec3<T> s = Vec3<T>::Zero();  // sliding variables
  Vec3<T> e = Vec3<T>::Zero();
  Vec3<T> edot = Vec3<T>::Zero();
  bool limited = false;  // output_limit clipped a channel
};

// Eq.(11): s = e + lambda |edot|^gamma sgn(edot).
template <class T> T attitude_sliding_surface(T e, T edot, T lambda, T gamma) {
  return e + lambda * sig(edot, gamma);
}

// Eq.(13)-(15), one channel:
//   U = [R(s) - edot] |edot|^(1-gamma) / (lambda gamma) - f(X2) + xi_ddot_d - rho s - d_hat
// with |edot| floored at edot_floor inside |edot|^(1-gamma) (the only singular factor).
template <class T>
T attitude_control_channel(const AttitudeNftsmcParams<T>& p, T lambda, T rho, T s, T edot, T drift,
                           T ref_acc, T d_hat) {
  const T s_b = clamp(s, -p.s_limit, p.s_limit);
  const T base = std::max(std::fabs(edot), p.edot_floor);
  const T gain = m::pow(base, T(1) - p.gamma) / (lambda * p.gamma);
  const T u = (reaching_law(p.reach, s_b) - edot) * gain - drift + ref_acc - rho * s_b - d_hat;
  return finite_clamp(u, p.output_limit);
}

// All three channels. e = xi - xi_d with the yaw error wrapped to [-pi, pi).
template <class T>
AttitudeLawOutput<T> attitude_nftsmc(const AttitudeNftsmcParams<T>& p, const Vec3<T>& angle,
                                     const Vec3<T>& rate, const AttitudeReference<T>& ref,
                                     const Vec3<T>& drift, const Vec3<T>& d_hat) {
  AttitudeLawOutput<T> out;
  for (int i = 0; i < 3; ++i) {
    const T e = attitude_angle_error<T>(angle, ref.angle, i);
    const T edot = rate(i) - ref.rate(i);
    out.e(i) = e;
    out.edot(i) = edot;
    out.s(i) = attitude_sliding_surface(e, edot, p.lambda(i), p.gamma);
    out.u(i) = attitude_control_channel(p, p.lambda(i), p.rho(i), out.s(i), edot, drift(i),
                                        ref.acc(i), d_hat(i));
    out.limited = out.limited || !(std::fabs(out.u(i)) < p.output_limit);
  }
  return out;
}

}  // namespace qc

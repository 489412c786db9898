// Position backstepping NFTSMC, Eq.(23)-(36), with the singularity guard of seed-notes Sec. 4.
//
// Exponents: s = eps + v_odd sig^g1(eps) + v_even sig^g2(epsdot). The text calls p, q "positive
// odd numbers" (the usual wording for one exponent p/q, 1 < p/q < 2); the printed equations use
// them separately. ExponentReading picks g1 = p and g2 = q (as printed) or g2 = p/q.
#pragma once
#include <algorithm>
#include <cmath>

#include "qc/core/math.hpp"
#include "qc/core/types.hpp"

namespace qc {

enum class ExponentReading { AsPrinted, Ratio };

template <class T> struct PositionNftsmcParams {
  T p = T(5), q = T(3);  // Sec. 4.1
  ExponentReading reading = ExponentReading::AsPrinted;
  Vec3<T> v_eps = Vec3<T>::Constant(T(20));    // v1, v3, v5
  Vec3<T> v_epsdot = Vec3<T>::Constant(T(5));  // v2, v4, v6
  Vec3<T> tau = Vec3<T>::Constant(T(5));       // tau1..tau3
  T c = T(3);  // Eq.(22) backstepping gain: appears only in the proof (20)-(22), not in (28)
  // Guard (deviation): |epsdot|^(1-g2) -> max(|epsdot|, epsdot_floor)^(1-g2); Eq.(28) as printed
  // is infinite at epsdot = 0 (seed-notes 2.3).
  T epsdot_floor = T(1e-2);
  T eps_limit = T(50);         // |eps| bound fed to the law (|eps|^5 stays finite in float)
  T epsdot_limit = T(50);      // |epsdot| bound fed to the law
  Vec3<T> output_limit = Vec3<T>(T(50), T(50), T(80));  // |Ux|, |Uy|, |Uz| [m/s^2]
};

template <class T> struct PositionLawOutput {
  Vec3<T> u = Vec3<T>::Zero();  // Ux, Uy, Uz [m/s^2]
  Vec3<T> s = Vec3<T>::Zero();
  Vec3<T> e = Vec3<T>::Zero();
  Vec3<T> edot = Vec3<T>::Zero();
  bool limited = false;  // output_limit clipped an axis
};

template <class T> T position_exponent_epsdot(const PositionNftsmcParams<T>& p) {
  return p.reading == ExponentReading::AsPrinted ? p.q : p.p / p.q;
}

// Eq.(23), (33), (34): s = eps + v1 |eps|^p sgn(eps) + v2 |epsdot|^q sgn(epsdot).
template <class T> T position_sliding_surface(T eps, T epsdot, T v1, T v2, T g1, T g2) {
  return eps + v1 * sig(eps, g1) + v2 * sig(epsdot, g2);
}

// Eq.(28), (35), (36), one axis (with the errata a2 -> a7, xddot_4 -> xddot_d, eps3dot -> eps2dot):
//   U = (-eps - epsdot - v1 g1 |eps|^(g1-1) epsdot) |epsdot|^(1-g2) / (v2 g2)
//       - tau s - f(X2) - d_hat + xddot_d
template <class T>
T position_control_axis(const PositionNftsmcParams<T>& p, T v1, T v2, T tau, T eps, T epsdot, T s,
                        T drift, T ref_acc, T d_hat, T limit) {
  const T g1 = p.p, g2 = position_exponent_epsdot(p);
  const T base = std::max(std::fabs(epsdot), p.epsdot_floor);
  const T gain = m::pow(base, T(1) - g2) / (v2 * g2);
  const T bracket = -eps - epsdot - v1 * g1 * m::pow(std::fabs(eps), g1 - T(1)) * epsdot;
  const T u = bracket * gain - tau * s - drift - d_hat + ref_acc;
  return finite_clamp(u, limit);
}

template <class T>
PositionLawOutput<T> position_nftsmc(const PositionNftsmcParams<T>& p, const Vec3<T>& pos,
                                     const Vec3<T>& vel, const Reference<T>& ref,
                                     const Vec3<T>& drift, const Vec3<T>& d_hat) {
  PositionLawOutput<T> out;
  const T g1 = p.p, g2 = position_exponent_epsdot(p);
  for (int i = 0; i < 3; ++i) {
    const T eps = clamp(pos(i) - ref.pos(i), -p.eps_limit, p.eps_limit);
    const T epsdot = clamp(vel(i) - ref.vel(i), -p.epsdot_limit, p.epsdot_limit);
    out.e(i) = eps;
    out.edot(i) = epsdot;
    out.s(i) = position_sliding_surface(eps, epsdot, p.v_eps(i), p.v_epsdot(i), g1, g2);
    out.u(i) = position_control_axis(p, p.v_eps(i), p.v_epsdot(i), p.tau(i), eps, epsdot, out.s(i),
                                     drift(i), ref.acc(i), d_hat(i), p.output_limit(i));
    out.limited = out.limited || !(std::fabs(out.u(i)) < p.output_limit(i));
  }
  return out;
}

}  // namespace qc

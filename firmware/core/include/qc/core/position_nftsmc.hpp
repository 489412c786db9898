// Position backstepping NFTSMC, Eq.(23)-(36), with the singularity guard of seed-notes Sec. 4.
//
// Exponents: s = eps + v_odd sig^g1(eps) + v_even sig^g2(epsdot). The text calls p, q "positive
// odd numbers" (the usual wording for one exponent p/q, 1 < p/q < 2); the printed equations use
// them separately. ExponentReading picks g1 = p and g2 = q (as printed) or g2 = p/q.
#pragma once
#include <algorithm>
#include <cmath>

#include "qc/core/compiler.hpp"
#include "qc/core/finite.hpp"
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

template <class T> T position_exponent_epsdot(const PositionNftsmcParams<T>& p) {
  return p.reading == ExponentReading::AsPrinted ? p.q : p.p / p.q;
}

// The parameters in the form the per-tick code uses (computed once at configuration). Both
// exponents enter only through |eps|^(g1-1) and |epsdot|^(g2-1) (needs g2 >= 1, as both
// readings give): p = 5 and q = 3 are evaluated by multiplication, 5/3 - 1 by one log2/exp2.
template <class T> struct PositionNftsmcCoeffs {
  AbsPower<T> eps_pow, epsdot_pow;  // g1 - 1, g2 - 1
  T floor_pow;                      // epsdot_floor^(g2-1): the guard on the shared power
  Vec3<T> v_eps, v_epsdot, tau;
  Vec3<T> v1_g1;                    // v1 g1
  Vec3<T> inv_v2_g2;                // 1/(v2 g2)
  T eps_limit, epsdot_limit;
  Vec3<T> output_limit;
};

template <class T> PositionNftsmcCoeffs<T> position_nftsmc_coeffs(const PositionNftsmcParams<T>& p) {
  PositionNftsmcCoeffs<T> c;
  const T g1 = p.p, g2 = position_exponent_epsdot(p);
  c.eps_pow = abs_power(g1 - T(1));
  c.epsdot_pow = abs_power(g2 - T(1));
  c.floor_pow = p.epsdot_floor > T(0) ? std::pow(p.epsdot_floor, g2 - T(1)) : T(0);
  c.v_eps = p.v_eps;
  c.v_epsdot = p.v_epsdot;
  c.tau = p.tau;
  for (int i = 0; i < 3; ++i) {
    c.v1_g1(i) = p.v_eps(i) * g1;
    c.inv_v2_g2(i) = T(1) / (p.v_epsdot(i) * g2);
  }
  c.eps_limit = p.eps_limit;
  c.epsdot_limit = p.epsdot_limit;
  c.output_limit = p.output_limit;
  return c;
}

template <class T> struct PositionLawOutput {
  Vec3<T> u = zero3<T>();  // Ux, Uy, Uz [m/s^2]
  Vec3<T> s = zero3<T>();
  Vec3<T> e = zero3<T>();
  Vec3<T> edot = zero3<T>();
  bool limited = false;  // output_limit clipped an axis
};

// Eq.(23), (33), (34): s = eps + v1 |eps|^p sgn(eps) + v2 |epsdot|^q sgn(epsdot), given
// eps_pow = |eps|^(g1-1) and epsdot_pow = |epsdot|^(g2-1).
template <class T> T position_sliding_surface_from_powers(T eps, T epsdot, T v1, T v2, T eps_pow, T epsdot_pow) {
  return eps + v1 * eps * eps_pow + v2 * epsdot * epsdot_pow;
}

template <class T> T position_sliding_surface(T eps, T epsdot, T v1, T v2, T g1, T g2) {
  return position_sliding_surface_from_powers(eps, epsdot, v1, v2, eval(abs_power(g1 - T(1)), eps),
                                              eval(abs_power(g2 - T(1)), epsdot));
}

// Eq.(28), (35), (36), axis i (with the errata a2 -> a7, xddot_4 -> xddot_d, eps3dot -> eps2dot):
//   U = (-eps - epsdot - v1 g1 |eps|^(g1-1) epsdot) |epsdot|^(1-g2) / (v2 g2)
//       - tau s - f(X2) - d_hat + xddot_d
// with |epsdot| floored at epsdot_floor inside |epsdot|^(1-g2):
// |epsdot|^(1-g2) -> 1/max(epsdot_pow, epsdot_floor^(g2-1)). One division.
template <class T>
T position_control_axis(const PositionNftsmcCoeffs<T>& c, int i, T eps, T epsdot, T eps_pow, T epsdot_pow,
                        T s, T drift, T ref_acc, T d_hat) {
  const T bracket = -eps - epsdot - c.v1_g1(i) * eps_pow * epsdot;
  const T u = bracket * c.inv_v2_g2(i) / std::max(epsdot_pow, c.floor_pow) - c.tau(i) * s - drift - d_hat + ref_acc;
  // finite_clamp(u, limit) with the finiteness test on the bits (finite.hpp): the same value.
  return finite_bits(u) ? clamp(u, -c.output_limit(i), c.output_limit(i)) : T(0);
}

// The same axis from the parameters (one v1, v2, tau, limit): the form the unit tests check.
template <class T>
T position_control_axis(const PositionNftsmcParams<T>& p, T v1, T v2, T tau, T eps, T epsdot, T s,
                        T drift, T ref_acc, T d_hat, T limit) {
  PositionNftsmcParams<T> one = p;
  one.v_eps(0) = v1;
  one.v_epsdot(0) = v2;
  one.tau(0) = tau;
  one.output_limit(0) = limit;
  const PositionNftsmcCoeffs<T> c = position_nftsmc_coeffs(one);
  return position_control_axis(c, 0, eps, epsdot, eval(c.eps_pow, eps), eval(c.epsdot_pow, epsdot), s, drift,
                               ref_acc, d_hat);
}

// Written into `out` (the controller's own record: no copy of the output per tick). Inlined
// into the outer step: no call, no stack arguments, drift and d_hat from its registers.
template <class T>
QC_ALWAYS_INLINE void position_nftsmc(const PositionNftsmcCoeffs<T>& c, const Vec3<T>& pos, const Vec3<T>& vel,
                                      const Reference<T>& ref, const Vec3<T>& drift, const Vec3<T>& d_hat,
                                      PositionLawOutput<T>& QC_RESTRICT out) {
  out.limited = false;
  for (int i = 0; i < 3; ++i) {
    const AxisError<T> err = position_axis_error(pos, vel, ref, i, c.eps_limit, c.epsdot_limit);
    out.e(i) = err.e;
    out.edot(i) = err.edot;
  }
  // The powers of all three axes first: each exponent's dispatch once (eval3); epsdot's (the
  // fractional one in the p/q reading) first, which leaves fewer values live across it.
  const Vec3<T> epsdot_pow = eval3(c.epsdot_pow, out.edot), eps_pow = eval3(c.eps_pow, out.e);
  for (int i = 0; i < 3; ++i) {
    const T eps = out.e(i), epsdot = out.edot(i);
    out.s(i) = position_sliding_surface_from_powers(eps, epsdot, c.v_eps(i), c.v_epsdot(i), eps_pow(i),
                                                    epsdot_pow(i));
    out.u(i) = position_control_axis(c, i, eps, epsdot, eps_pow(i), epsdot_pow(i), out.s(i), drift(i),
                                     ref.acc(i), d_hat(i));
    out.limited = out.limited || !(std::fabs(out.u(i)) < c.output_limit(i));
  }
}

template <class T>
PositionLawOutput<T> position_nftsmc(const PositionNftsmcCoeffs<T>& c, const Vec3<T>& pos,
                                     const Vec3<T>& vel, const Reference<T>& ref,
                                     const Vec3<T>& drift, const Vec3<T>& d_hat) {
  PositionLawOutput<T> out;
  position_nftsmc(c, pos, vel, ref, drift, d_hat, out);
  return out;
}

template <class T>
PositionLawOutput<T> position_nftsmc(const PositionNftsmcParams<T>& p, const Vec3<T>& pos,
                                     const Vec3<T>& vel, const Reference<T>& ref,
                                     const Vec3<T>& drift, const Vec3<T>& d_hat) {
  return position_nftsmc(position_nftsmc_coeffs(p), pos, vel, ref, drift, d_hat);
}

}  // namespace qc

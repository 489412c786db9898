// Nonlinear disturbance observer, Eq.(3), for three channels of xdot2 = f(X2) + U + d.
//
// Eq.(3) gives d_hat = Z + L X2 with d_hat' = -L d_hat + L (X2' - f - U) (Eq.(5), corrected).
// Discretisation over one period h, exact for X2 linear in t and U held (zero-order hold), f
// by the trapezoid rule:
//   d_hat(k) = a d_hat(k-1) + (1 - a) [ (X2(k) - X2(k-1))/h - (f(k-1) + f(k))/2 - U(k-1) ],
//   a = exp(-L h), computed once when the period is set (no transcendental call per step).
// Forward Euler, or holding L X2 constant over the period, leaves a bias ~ L h X2'/2 that this
// form removes (tests/unit/test_ndo.cpp measures both). Eq.(3)'s own state Z = d_hat - L X2 is
// not needed per step: ndo_observer_state gives it on demand.
#pragma once
#include <cmath>

#include "qc/core/math.hpp"
#include "qc/core/types.hpp"

namespace qc {

template <class T> struct NdoParams {
  Vec3<T> gain = Vec3<T>::Constant(T(15));  // L per channel (Sec. 4.1: 15)
  T estimate_limit = T(1e3);                // |d_hat| bound (anti-windup; not in the paper)
};

template <class T> struct NdoCoeffs {
  Vec3<T> gain;
  Vec3<T> decay;  // exp(-L h)
  Vec3<T> gain_of_innovation;  // 1 - exp(-L h)
  T rate;         // 1/h
  T estimate_limit;
};

template <class T> struct NdoState {
  Vec3<T> d_hat = zero3<T>();
  Vec3<T> x2_prev = zero3<T>();  // X2 and f(X2) at the start of the period just ended
  Vec3<T> f_prev = zero3<T>();
  bool started = false;
};

template <class T> NdoCoeffs<T> ndo_discretise(const NdoParams<T>& p, T period_s) {
  NdoCoeffs<T> c;
  c.gain = p.gain;
  for (int i = 0; i < 3; ++i) {
    c.decay(i) = std::exp(-p.gain(i) * period_s);
    c.gain_of_innovation(i) = T(1) - c.decay(i);
  }
  c.rate = T(1) / period_s;
  c.estimate_limit = p.estimate_limit;
  return c;
}

// Eq.(3) over the period just ended (U: the input actually applied during it), evaluated at
// the new sample X2(k). The first call starts at d_hat = 0. d_hat is bounded per channel; the
// bound acts on the state itself, so the estimate cannot wind up beyond it. Returns st.d_hat
// (a reference: the caller copies it where it needs it, no by-value return through the stack).
template <class T>
const Vec3<T>& ndo_update(const NdoCoeffs<T>& c, NdoState<T>& QC_RESTRICT st, const Vec3<T>& x2, const Vec3<T>& f,
                   const Vec3<T>& u_applied_last) {
  if (st.started) {
    const Vec3<T> x2dot = (x2 - st.x2_prev) * c.rate;
    const Vec3<T> innovation = x2dot - T(0.5) * (st.f_prev + f) - u_applied_last;
    st.d_hat = c.decay.cwiseProduct(st.d_hat) + c.gain_of_innovation.cwiseProduct(innovation);
  } else {
    st.d_hat = zero3<T>();
    st.started = true;
  }
  // A finite sum means every element is finite (NaN and Inf propagate): one check on the
  // common path, the per-element fallbacks only when it fails (same results either way).
  if (sum_is_finite(st.d_hat)) {
    for (int i = 0; i < 3; ++i) st.d_hat(i) = clamp(st.d_hat(i), -c.estimate_limit, c.estimate_limit);
  } else {
    for (int i = 0; i < 3; ++i) st.d_hat(i) = finite_clamp(st.d_hat(i), c.estimate_limit);
  }
  st.x2_prev = x2;
  st.f_prev = f;
  if (!sum_is_finite(x2) || !sum_is_finite(f)) {
    for (int i = 0; i < 3; ++i) {
      if (!std::isfinite(x2(i))) st.x2_prev(i) = T(0);
      if (!std::isfinite(f(i))) st.f_prev(i) = T(0);
    }
  }
  return st.d_hat;
}

// Eq.(3)'s observer state Z = d_hat - L X2 at the last sample (X2 non-finite elements as 0).
template <class T> Vec3<T> ndo_observer_state(const NdoCoeffs<T>& c, const NdoState<T>& st) {
  return st.d_hat - c.gain.cwiseProduct(st.x2_prev);
}

}  // namespace qc

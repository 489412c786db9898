// Nonlinear disturbance observer, Eq.(3), for three channels of xdot2 = f(X2) + U + d.
//
// Discretisation: with w = L X2 + f(X2) + U held over one period h (zero-order hold),
// Zdot = -L Z - L w is linear and is integrated exactly:
//   Z(k) = exp(-L h) Z(k-1) - (1 - exp(-L h)) w(k-1).
// exp(-L h) is computed once when the period is set, so the step has no transcendental call.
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
  T estimate_limit;
};

template <class T> struct NdoState {
  Vec3<T> z = Vec3<T>::Zero();
  Vec3<T> x2_prev = Vec3<T>::Zero();  // X2 and f(X2) at the start of the period just ended
  Vec3<T> f_prev = Vec3<T>::Zero();
  bool started = false;
};

template <class T> NdoCoeffs<T> ndo_discretise(const NdoParams<T>& p, T period_s) {
  NdoCoeffs<T> c;
  c.gain = p.gain;
  for (int i = 0; i < 3; ++i) c.decay(i) = std::exp(-p.gain(i) * period_s);
  c.estimate_limit = p.estimate_limit;
  return c;
}

// Eq.(3): advance Z over the period just ended (input w = L X2 + f + U of that period, U the
// input actually applied), then d_hat = Z + L X2 at the new sample. On the first call Z starts at
// -L X2 (d_hat = 0). d_hat is bounded; when the bound clips, Z is moved with it (no wind-up).
template <class T>
Vec3<T> ndo_update(const NdoCoeffs<T>& c, NdoState<T>& st, const Vec3<T>& x2, const Vec3<T>& f,
                   const Vec3<T>& u_applied_last) {
  if (st.started) {
    const Vec3<T> w = c.gain.cwiseProduct(st.x2_prev) + st.f_prev + u_applied_last;
    st.z = c.decay.cwiseProduct(st.z) - (Vec3<T>::Ones() - c.decay).cwiseProduct(w);
  } else {
    st.z = -c.gain.cwiseProduct(x2);
    st.started = true;
  }
  st.x2_prev = x2;
  st.f_prev = f;
  Vec3<T> d_hat;
  for (int i = 0; i < 3; ++i) {
    const T raw = st.z(i) + c.gain(i) * x2(i);
    d_hat(i) = finite_clamp(raw, c.estimate_limit);
    if (d_hat(i) != raw) st.z(i) = d_hat(i) - c.gain(i) * x2(i);
    if (!std::isfinite(st.z(i))) st.z(i) = T(0);
  }
  return d_hat;
}

}  // namespace qc

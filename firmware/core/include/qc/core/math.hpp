// Scalar helpers shared by the laws. Every function is total: finite in, finite out.
#pragma once
#include <cmath>

namespace qc {

template <class T> constexpr T kPi = T(3.14159265358979323846);

template <class T> inline T sgn(T x) { return x > T(0) ? T(1) : (x < T(0) ? T(-1) : T(0)); }

// sig^r(x) = |x|^r sgn(x), the signed power used throughout the paper.
template <class T> inline T sig(T x, T r) { return sgn(x) * std::pow(std::fabs(x), r); }

template <class T> inline T clamp(T x, T lo, T hi) { return x < lo ? lo : (x > hi ? hi : x); }

// Remark 3: sat(s) = sgn(s) for |s| >= width, s/width inside. width <= 0 gives sgn(s).
template <class T> inline T sat(T s, T width) {
  if (!(width > T(0))) return sgn(s);
  return clamp(s / width, T(-1), T(1));
}

// Wrap an angle to [-pi, pi).
template <class T> inline T wrap_pi(T a) {
  if (!std::isfinite(a)) return T(0);
  a = std::fmod(a + kPi<T>, T(2) * kPi<T>);
  if (a < T(0)) a += T(2) * kPi<T>;
  return a - kPi<T>;
}

// NaN/Inf are replaced by `fallback`; finite values are clamped to [-limit, limit].
template <class T> inline T finite_clamp(T x, T limit, T fallback = T(0)) {
  if (!std::isfinite(x)) return fallback;
  return clamp(x, -limit, limit);
}

}  // namespace qc

// Scalar helpers shared by the laws. Every function is total: finite in, finite out.
#pragma once
#include <cmath>
#include <cstdint>

#include "qc/core/fast_math.hpp"

// QC_FAST_MATH = 1 (default): float calls in the laws go to the bounded-time kernels of
// fast_math.hpp; 0: to libm. Double (the host reference) always uses libm.
#ifndef QC_FAST_MATH
#define QC_FAST_MATH 1
#endif

namespace qc {

// The transcendental functions the laws call, one place to switch implementation.
namespace m {
template <class T> inline T pow(T x, T r) { return std::pow(x, r); }
template <class T> inline T exp(T x) { return std::exp(x); }
template <class T> inline T asin(T x) { return std::asin(x); }
template <class T> inline T atan2(T y, T x) { return std::atan2(y, x); }
template <class T> inline void sincos(T a, T& s, T& c) {
  s = std::sin(a);
  c = std::cos(a);
}
#if QC_FAST_MATH
inline float pow(float x, float r) { return fast::fast_pow(x, r); }
inline float exp(float x) { return fast::fast_exp(x); }
inline float asin(float x) { return fast::fast_asin(x); }
inline float atan2(float y, float x) { return fast::fast_atan2(y, x); }
inline void sincos(float a, float& s, float& c) { fast::fast_sincos(a, s, c); }
#endif
}  // namespace m


template <class T> constexpr T kPi = T(3.14159265358979323846);

template <class T> inline T sgn(T x) { return x > T(0) ? T(1) : (x < T(0) ? T(-1) : T(0)); }

// sig^r(x) = |x|^r sgn(x), the signed power used throughout the paper.
template <class T> inline T sig(T x, T r) { return sgn(x) * m::pow(std::fabs(x), r); }

template <class T> inline T clamp(T x, T lo, T hi) { return x < lo ? lo : (x > hi ? hi : x); }

// Remark 3: sat(s) = sgn(s) for |s| >= width, s/width inside. width <= 0 gives sgn(s).
template <class T> inline T sat(T s, T width) {
  if (!(width > T(0))) return sgn(s);
  return clamp(s / width, T(-1), T(1));
}

// Wrap an angle to [-pi, pi) in bounded time (one floor; no fmod loop). Non-finite -> 0.
template <class T> inline T wrap_pi(T a) {
  if (!std::isfinite(a)) return T(0);
  if (a >= -kPi<T> && a < kPi<T>) return a;  // the common case: already wrapped
  const T two_pi = T(2) * kPi<T>;
  const T turns = (a + kPi<T>) * (T(1) / two_pi);
  const T k = std::fabs(turns) < T(1e6) ? T(std::int64_t(turns) - (turns < T(std::int64_t(turns)) ? 1 : 0))
                                        : std::floor(turns);
  T w = a - two_pi * k;
  if (w >= kPi<T>) w -= two_pi;  // rounding at the upper edge
  if (w < -kPi<T>) w = -kPi<T>;
  return w;
}

// Attitude error of channel i (0 roll, 1 pitch, 2 yaw): angle - reference, yaw wrapped to [-pi, pi).
template <class T, class V> inline T attitude_angle_error(const V& angle, const V& ref, int i) {
  const T e = angle(i) - ref(i);
  return i == 2 ? wrap_pi(e) : e;
}

// NaN/Inf are replaced by `fallback`; finite values are clamped to [-limit, limit].
template <class T> inline T finite_clamp(T x, T limit, T fallback = T(0)) {
  if (!std::isfinite(x)) return fallback;
  return clamp(x, -limit, limit);
}

}  // namespace qc

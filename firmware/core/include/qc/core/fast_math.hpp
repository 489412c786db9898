// Bounded-time math kernels for the control step (no libm calls, no data-dependent loops).
// Each has a stated domain and an accuracy bound tested in tests/unit/test_fast_math.cpp:
//   fast_log2(x)      x > 0 normal            abs error  <= 2e-7 + 6e-8 |log2 x| (result rounding)
//   fast_exp2(y)      y in [-126, 127]        rel error  <= 3e-7 (float); clamped outside
//   fast_pow(x, r)    x >= 0, |r log2 x| <= 126  rel error <= 2e-6 + 2e-7 |r log2 x|
//   fast_exp(x)       x in [-87, 88]          rel error  <= 3e-7 + 7e-8 |x| (clamped outside)
//   fast_atan2(y, x)  any finite y, x         abs error  <= 4e-7 rad
//   fast_asin(x)      x in [-1, 1] (clamped)  abs error  <= 1e-6 rad
//   fast_sincos(a)    |a| <= 1e4 rad          abs error  <= 5e-7 (|a| <= 2 pi), grows ~1e-7 |a|
// Polynomials are truncated Taylor series on reduced ranges small enough that the truncation
// error is below float rounding (the bound of each term is in its comment).
#pragma once
#include <cmath>
#include <cstdint>
#include <cstring>

namespace qc::fast {

namespace detail {
inline std::uint32_t bits(float x) {
  std::uint32_t u;
  std::memcpy(&u, &x, sizeof u);
  return u;
}
inline float from_bits(std::uint32_t u) {
  float x;
  std::memcpy(&x, &u, sizeof x);
  return x;
}
// floor for |x| < 2^31 by one float->int conversion (VCVT; newlib's floorf is an out-of-line
// call, the M4 FPU has no rounding instruction). Callers keep x in range.
inline float floor_small(float x) {
  const float t = float(static_cast<std::int32_t>(x));  // rounds towards zero
  return t > x ? t - 1.0f : t;
}
}  // namespace detail

// log2 x = e + log2 m, m in [sqrt(1/2), sqrt(2)); log2 m = (2/ln 2) atanh(t), t = (m-1)/(m+1),
// |t| <= 0.1716: the series to t^9 leaves (2/ln2) t^11/11 < 1.1e-9.
inline float fast_log2(float x) {
  std::uint32_t u = detail::bits(x);
  int e = int((u >> 23) & 0xFFu) - 127;
  u = (u & 0x007FFFFFu) | 0x3F800000u;  // mantissa in [1, 2)
  float m = detail::from_bits(u);
  if (m > 1.41421356f) {
    m *= 0.5f;
    ++e;
  }
  const float t = (m - 1.0f) / (m + 1.0f), t2 = t * t;
  const float p = 2.88539008f + t2 * (0.961796694f + t2 * (0.577078016f + t2 * (0.412198583f + t2 * 0.320598898f)));
  return float(e) + t * p;
}

// 2^y = 2^n 2^f, n = round(y), |f| <= 1/2: Taylor of exp(f ln 2) to degree 7 leaves
// (ln2/2)^8/8! < 5e-9.
inline float fast_exp2(float y) {
  y = y < -126.0f ? -126.0f : (y > 127.0f ? 127.0f : y);
  const float n = detail::floor_small(y + 0.5f);
  const float f = (y - n) * 0.693147181f;
  const float p = 1.0f + f * (1.0f + f * (0.5f + f * (1.66666672e-1f + f * (4.16666679e-2f +
                  f * (8.33333377e-3f + f * (1.38888892e-3f + f * 1.98412701e-4f))))));
  return p * detail::from_bits(std::uint32_t(int(n) + 127) << 23);
}

// x^r for x >= 0 (0 for x <= 0 or NaN, as the laws' |.|^r expects for r > 0).
inline float fast_pow(float x, float r) {
  if (!(x > 0.0f)) return 0.0f;
  if (x > 3.4e38f) x = 3.4e38f;
  if (x < 1.18e-38f) x = 1.18e-38f;  // denormals: treated as the smallest normal
  return fast_exp2(r * fast_log2(x));
}

inline float fast_exp(float x) { return fast_exp2(x * 1.44269504f); }

// atan on |z| <= tan(pi/12) = 0.2679: series to z^9 leaves z^11/11 < 4.8e-8.
inline float atan_kernel(float z) {
  const float z2 = z * z;
  return z * (1.0f + z2 * (-0.333333343f + z2 * (0.2f + z2 * (-0.142857149f + z2 * 0.111111112f))));
}

// Reduction: |y/x| -> [0, 1] by swapping, then -> [0, tan(pi/12)] by the pi/6 shift.
inline float fast_atan2(float y, float x) {
  const float ay = std::fabs(y), ax = std::fabs(x);
  if (!(ay > 0.0f) && !(ax > 0.0f)) return 0.0f;
  const bool swap = ay > ax;
  float z = swap ? ax / ay : ay / ax;  // in [0, 1]
  float base = 0.0f;
  if (z > 0.267949194f) {
    z = (z - 0.577350269f) / (1.0f + 0.577350269f * z);
    base = 0.523598776f;
  }
  float a = base + atan_kernel(z);
  if (swap) a = 1.57079633f - a;
  if (x < 0.0f) a = 3.14159265f - a;
  return y < 0.0f ? -a : a;
}

inline float fast_atan(float z) { return fast_atan2(z, 1.0f); }

// asin x = atan2(x, sqrt((1-x)(1+x))): no cancellation near |x| = 1.
inline float fast_asin(float x) {
  x = x < -1.0f ? -1.0f : (x > 1.0f ? 1.0f : x);
  if (!(x == x)) return 0.0f;
  return fast_atan2(x, std::sqrt((1.0f - x) * (1.0f + x)));
}

// sin and cos together. q = round(a / (pi/2)), r = a - q pi/2 (two-constant Cody-Waite split),
// |r| <= pi/4: sin to r^9 leaves r^11/11! < 2e-9, cos to r^8 leaves r^10/10! < 2.5e-8.
inline void fast_sincos(float a, float& s, float& c) {
  if (!(std::fabs(a) <= 1e4f)) a = 0.0f;  // NaN/Inf/huge: defined, bounded (callers wrap first)
  const float q = detail::floor_small(a * 0.636619772f + 0.5f);
  const float r = (a - q * 1.57079625f) - q * 7.54978995e-8f;
  const float r2 = r * r;
  const float sr = r * (1.0f + r2 * (-0.166666672f + r2 * (8.33333377e-3f + r2 * (-1.98412701e-4f + r2 * 2.75573188e-6f))));
  const float cr = 1.0f + r2 * (-0.5f + r2 * (4.16666679e-2f + r2 * (-1.38888892e-3f + r2 * 2.48015876e-5f)));
  const int quadrant = int(q) & 3;
  switch (quadrant) {
    case 0: s = sr; c = cr; break;
    case 1: s = cr; c = -sr; break;
    case 2: s = -sr; c = -cr; break;
    default: s = -cr; c = sr; break;
  }
}

}  // namespace qc::fast

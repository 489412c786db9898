// Bounded-time math kernels for the control step (no libm calls, no data-dependent loops, no
// float->int conversions). Each has a stated domain and an accuracy bound tested in
// tests/unit/test_fast_math.cpp:
//   fast_log2(x)          x > 0 normal         abs error <= 2e-7 + 6e-8 |log2 x| (result rounding)
//   fast_exp2_in_range(y) y in [-126, 127]     rel error <= 3e-7 (no clamp: callers bound y)
//   fast_exp2(y)          any y                the same, y clamped to [-126, 127] first
//   fast_pow(x, r)        x >= 0, |r log2 x| <= 126  rel error <= 2e-6 + 2e-7 |r log2 x|
//   fast_exp(x)           x in [-87, 88]       rel error <= 3e-7 + 7e-8 |x| (clamped outside)
//   fast_atan2(y, x)      any finite y, x      abs error <= 4e-7 rad
//   fast_asin(x)          x in [-1, 1] (clamped)  abs error <= 1e-6 rad
//   fast_sincos(a)        |a| <= 1e4 rad       abs error <= 5e-7 (|a| <= 2 pi), grows ~1e-7 |a|
// log2 and exp2 reduce by 16-entry tables (log2: the top four mantissa bits; exp2: n mod 16)
// and then need only a degree-4 / degree-3 series; rounding to an integer is the magic-number
// addition (x + 1.5 * 2^23), whose low mantissa bits are the integer.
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
}  // namespace detail

// log2 x = e + log2 m, m in [1, 2). A 16-entry table splits [1, 2) at the top four mantissa
// bits; c is the centre of m's sixteenth, so u = (m - c)/c has |u| <= 1/33 (m - c is exact)
// and log2 m = log2 c + log2(1 + u). The series of ln(1 + u) to u^4 leaves u^5/5 < 7e-9.
// No division, no branch.
namespace detail {
struct Log2Entry {
  float c, inv_c, log2_c;
};
inline constexpr Log2Entry kLog2Table[16] = {
    {0x1.08p+0f, 0x1.f07c2p-1f, 0x1.6bad38p-5f}, {0x1.18p+0f, 0x1.d41d42p-1f, 0x1.08c588p-3f},
    {0x1.28p+0f, 0x1.bacf92p-1f, 0x1.acf5e2p-3f}, {0x1.38p+0f, 0x1.a41a42p-1f, 0x1.24407ap-2f},
    {0x1.48p+0f, 0x1.8f9c18p-1f, 0x1.6e221cp-2f}, {0x1.58p+0f, 0x1.7d05f4p-1f, 0x1.b47ecp-2f},
    {0x1.68p+0f, 0x1.6c16c2p-1f, 0x1.f7a856p-2f}, {0x1.78p+0f, 0x1.5c9882p-1f, 0x1.1bf312p-1f},
    {0x1.88p+0f, 0x1.4e5e0ap-1f, 0x1.3abb4p-1f},  {0x1.98p+0f, 0x1.414142p-1f, 0x1.584822p-1f},
    {0x1.a8p+0f, 0x1.3521dp-1f, 0x1.74b1fep-1f},  {0x1.b8p+0f, 0x1.29e412p-1f, 0x1.900e62p-1f},
    {0x1.c8p+0f, 0x1.1f7048p-1f, 0x1.aa709p-1f},  {0x1.d8p+0f, 0x1.15b1e6p-1f, 0x1.c3e9cap-1f},
    {0x1.e8p+0f, 0x1.0c9714p-1f, 0x1.dc899ap-1f}, {0x1.f8p+0f, 0x1.041042p-1f, 0x1.f45e08p-1f}};
// Bit patterns of 2^(i/16), i = 0..15 (float-rounded).
inline constexpr std::uint32_t kExp2Bits[16] = {
    0x3F800000u, 0x3F85AAC3u, 0x3F8B95C2u, 0x3F91C3D3u, 0x3F9837F0u, 0x3F9EF532u, 0x3FA5FED7u, 0x3FAD583Fu,
    0x3FB504F3u, 0x3FBD08A4u, 0x3FC5672Au, 0x3FCE248Cu, 0x3FD744FDu, 0x3FE0CCDFu, 0x3FEAC0C7u, 0x3FF5257Du};
constexpr float kRoundMagic = 12582912.0f;  // 1.5 * 2^23: x + magic rounds x to an integer
}  // namespace detail

// For x > 0 normal (callers pass |x| floored at the smallest normal: see qc::log2_abs).
inline float fast_log2(float x) {
  const std::uint32_t u = detail::bits(x);
  const detail::Log2Entry& t = detail::kLog2Table[(u >> 19) & 15u];
  const float m = detail::from_bits((u & 0x007FFFFFu) | 0x3F800000u);
  const float v = (m - t.c) * t.inv_c;
  const float ln1pv = v * (1.0f + v * (-0.5f + v * (0.333333343f + v * -0.25f)));
  return float(int(u >> 23) - 127) + (t.log2_c + ln1pv * 1.44269504f);  // one rounding at |result|
}

// 2^y = 2^e 2^(i/16) e^r: n = round(16 y) by the magic-number addition (no float->int
// conversion, no floor), i = n mod 16 from a table, e = n div 16 added to the table entry's
// exponent field, r = (y - n/16) ln 2, |r| <= ln2/32; e^r to r^3 leaves r^4/24 < 1e-8.
// Precondition y in [-126, 127] (the callers' arguments are bounded by construction; NaN gives
// NaN); fast_exp2 below clamps first.
inline float fast_exp2_in_range(float y) {
  const float t = y * 16.0f + detail::kRoundMagic;
  const std::uint32_t n_bits = detail::bits(t);  // 0x4B400000 + n: low bits are n (two's complement)
  const float r = (y - (t - detail::kRoundMagic) * 0.0625f) * 0.693147181f;
  const float er = 1.0f + r * (1.0f + r * (0.5f + r * 0.166666672f));
  // (n & ~15) << 19 == (n div 16) << 23, and the 0x4B400000 offset shifts out entirely.
  const std::uint32_t scale = detail::kExp2Bits[n_bits & 15u] + ((n_bits & ~15u) << 19);
  return detail::from_bits(scale) * er;
}

inline float fast_exp2(float y) {
  return fast_exp2_in_range(y < -126.0f ? -126.0f : (y > 127.0f ? 127.0f : y));
}

// x^r for x >= 0 (0 for x <= 0 or NaN, as the laws' |.|^r expects for r > 0).
inline float fast_pow(float x, float r) {
  if (!(x > 0.0f)) return 0.0f;
  if (x > 3.4e38f) x = 3.4e38f;
  if (x < 1.18e-38f) x = 1.18e-38f;  // denormals: treated as the smallest normal
  return fast_exp2(r * fast_log2(x));
}

inline float fast_exp(float x) { return fast_exp2(x * 1.44269504f); }

// atan on [0, 1]: atan z = z P(z^2), P of degree 7 fitted (iteratively reweighted least
// squares towards minimax, in double, then rounded to float): abs error 1.1e-7 in float.
inline float atan_kernel(float z) {
  const float u = z * z;
  return z * (0x1.ffffeap-1f + u * (-0x1.554c3cp-2f + u * (0x1.98818p-3f + u * (-0x1.1cd988p-3f +
              u * (0x1.8af322p-4f + u * (-0x1.ca0c84p-5f + u * (0x1.66396cp-6f + u * -0x1.09bea2p-8f)))))));
}

// Reduction: |y/x| -> [0, 1] by swapping (one division), then the quadrant.
inline float fast_atan2(float y, float x) {
  const float ay = std::fabs(y), ax = std::fabs(x);
  if (!(ay > 0.0f) && !(ax > 0.0f)) return 0.0f;
  const bool swap = ay > ax;
  const float z = swap ? ax / ay : ay / ax;  // in [0, 1]
  float a = atan_kernel(z);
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

// sin and cos together. q = round(a / (pi/2)) by the magic-number addition (its low bits give
// the quadrant), r = a - q pi/2 (two-constant Cody-Waite split), |r| <= pi/4, then the minimax
// polynomials of Cephes' sinf/cosf on [-pi/4, pi/4] (relative error about 3e-8 there).
inline void fast_sincos(float a, float& s, float& c) {
  if (!(std::fabs(a) <= 1e4f)) a = 0.0f;  // NaN/Inf/huge: defined, bounded (callers wrap first)
  const float t = a * 0.636619772f + detail::kRoundMagic;
  const float q = t - detail::kRoundMagic;
  const float r = (a - q * 1.57079625f) - q * 7.54978995e-8f;
  const float r2 = r * r;
  const float sr = r + r * r2 * (-1.6666654611e-1f + r2 * (8.3321608736e-3f + r2 * -1.9515295891e-4f));
  const float cr = 1.0f - 0.5f * r2 + r2 * r2 * (4.166664568298827e-2f + r2 * (-1.388731625493765e-3f + r2 * 2.443315711809948e-5f));
  // Quadrant q: (s, c) = (sr, cr), (cr, -sr), (-sr, -cr), (-cr, sr). Signs by flipping the
  // sign bit (no branch); the swap is a select.
  const std::uint32_t quadrant = detail::bits(t);
  const bool swap = (quadrant & 1u) != 0;
  const float s0 = swap ? cr : sr, c0 = swap ? sr : cr;
  s = detail::from_bits(detail::bits(s0) ^ ((quadrant & 2u) << 30));
  c = detail::from_bits(detail::bits(c0) ^ (((quadrant + 1u) & 2u) << 30));
}

}  // namespace qc::fast

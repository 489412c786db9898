// Branch-free NaN/Inf fallback: the finiteness test on the bits for float (an integer compare
// and select, no FP compare, flag transfer and branch), the same values as std::isfinite.
#pragma once
#include <cmath>
#include <cstdint>
#include <cstring>

namespace qc {

// std::isfinite(x); for float by the bits: Inf and NaN have all exponent bits set, i.e.
// (bits << 1) >= 0xff000000.
template <class T> inline bool finite_bits(T x) { return std::isfinite(x); }
template <> inline bool finite_bits<float>(float x) {
  std::uint32_t b;
  std::memcpy(&b, &x, sizeof b);
  return (b << 1) < 0xff000000u;
}

// x if finite, else 0.
template <class T> inline T finite_or_zero(T x) { return finite_bits(x) ? x : T(0); }

}  // namespace qc

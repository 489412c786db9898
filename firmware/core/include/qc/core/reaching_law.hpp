// The improved double-power reaching law, Eq.(12) (read as sdot = R(s), Delta = |s| - 1).
#pragma once
#include <cmath>

#include "qc/core/math.hpp"

namespace qc {

template <class T> struct ReachingLawParams {
  T k1 = T(1.5), k2 = T(1.2);  // Sec. 4.1
  T c1 = T(1.2), c2 = T(1.4);
  T alpha = T(1.02), beta = T(0.9);
  T boundary_layer = T(0);  // Remark 3: sat(s/width) replaces sgn(s); 0 keeps sgn
};

// Eq.(12): R(s) = -2k1/(1+exp(-c1 D)) |s|^alpha sgn(s) - 2k2 exp(-c2 D)/(1+exp(-c2 D)) |s|^beta sgn(s).
// exp(-c2 D)/(1+exp(-c2 D)) is evaluated as 1/(1+exp(c2 D)): no Inf/Inf for large |s|.
template <class T> T reaching_law(const ReachingLawParams<T>& p, T s) {
  const T abs_s = std::fabs(s);
  const T delta = abs_s - T(1);
  const T sw = sat(s, p.boundary_layer);
  const T far = T(2) * p.k1 / (T(1) + m::exp(-p.c1 * delta));
  const T near = T(2) * p.k2 / (T(1) + m::exp(p.c2 * delta));
  return -(far * m::pow(abs_s, p.alpha) + near * m::pow(abs_s, p.beta)) * sw;
}

}  // namespace qc

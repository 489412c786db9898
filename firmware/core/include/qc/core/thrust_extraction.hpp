// Eq.(39): the position law's thrust vector [Ux Uy Uz] -> U4, phi_d, theta_d.
// Corrected per seed-notes: sin/cos of psi inside (not phi_d), and Uz > 0 enforced.
#pragma once
#include <cmath>

#include "qc/core/math.hpp"
#include "qc/core/types.hpp"

namespace qc {

template <class T> struct ThrustExtractionParams {
  T uz_min = T(2.0);                // U_z floor [m/s^2] (deviation: Eq.(39) needs U_z > 0)
  T tilt_max = T(0.6);              // max angle of the thrust vector from vertical [rad]
  T u4_max = T(1e3);                // |U4| bound [m/s^2]
};

template <class T> struct ThrustCommand {
  T u4 = T(0);
  T phi_d = T(0), theta_d = T(0);
  Vec3<T> u_used = Vec3<T>::Zero();  // the thrust vector after floor and tilt limit
  bool uz_floored = false;
  bool tilt_limited = false;
};

// Limits first (altitude has priority: U_z is floored, then the horizontal part is scaled to
// the tilt cone), then the exact inverse of Eq.(2)'s thrust direction:
//   U4 = |U|, phi_d = asin((Ux s_psi - Uy c_psi)/U4), theta_d = atan((Ux c_psi + Uy s_psi)/Uz).
template <class T>
ThrustCommand<T> thrust_vector_to_attitude(const ThrustExtractionParams<T>& p, const Vec3<T>& u,
                                           T psi) {
  ThrustCommand<T> out;
  T ux = std::isfinite(u(0)) ? u(0) : T(0);
  T uy = std::isfinite(u(1)) ? u(1) : T(0);
  T uz = std::isfinite(u(2)) ? u(2) : p.uz_min;
  if (uz < p.uz_min) {
    uz = p.uz_min;
    out.uz_floored = true;
  }
  const T horiz = std::sqrt(ux * ux + uy * uy);
  T st, ct;
  m::sincos(p.tilt_max, st, ct);
  const T horiz_max = uz * st / ct;
  if (horiz > horiz_max) {
    const T k = horiz_max / horiz;
    ux *= k;
    uy *= k;
    out.tilt_limited = true;
  }
  T u4 = std::sqrt(ux * ux + uy * uy + uz * uz);
  if (u4 > p.u4_max) {  // scale the whole vector: direction kept
    const T k = p.u4_max / u4;
    ux *= k;
    uy *= k;
    uz *= k;
    u4 = p.u4_max;
  }
  T sp, cp;
  m::sincos(wrap_pi(psi), sp, cp);
  out.u4 = u4;
  out.phi_d = m::asin(clamp((ux * sp - uy * cp) / u4, T(-1), T(1)));
  out.theta_d = m::atan2(ux * cp + uy * sp, uz);  // = atan(./uz) since uz >= uz_min > 0
  out.u_used = Vec3<T>(ux, uy, uz);
  return out;
}

}  // namespace qc

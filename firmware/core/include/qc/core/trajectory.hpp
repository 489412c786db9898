// Reference trajectories. The paper's (Sec. 4.2): [sin t, cos t, 3t] m with psi_d = pi/3.
#pragma once
#include <cmath>

#include "qc/core/math.hpp"
#include "qc/core/types.hpp"

namespace qc {

enum class TrajectoryKind { PaperHelix, Hover };

template <class T> struct TrajectoryParams {
  TrajectoryKind kind = TrajectoryKind::PaperHelix;
  T radius = T(1);       // [m]
  T omega = T(1);        // [rad/s]
  T climb_rate = T(3);   // [m/s]
  T yaw = T(1.0471975511965976);  // psi_d = pi/3
  Vec3<T> hover_point = Vec3<T>::Zero();
};

// The phase omega t is reduced in double (one floor: bounded cost, exact enough for days of
// flight), then sin/cos run in T through m::sincos.
template <class T> Reference<T> trajectory_at(const TrajectoryParams<T>& p, double t_s) {
  Reference<T> r;
  r.yaw = p.yaw;
  if (p.kind == TrajectoryKind::Hover) {
    r.pos = p.hover_point;
    return r;
  }
  const double two_pi = 6.283185307179586;
  const double wt = double(p.omega) * t_s;
  const T phase = T(wt - two_pi * std::floor(wt * (1.0 / two_pi) + 0.5));  // in [-pi, pi]
  T s, c;
  m::sincos(phase, s, c);
  const T w = p.omega, a = p.radius;
  r.pos = Vec3<T>(a * s, a * c, T(double(p.climb_rate) * t_s));
  r.vel = Vec3<T>(a * w * c, -a * w * s, p.climb_rate);
  r.acc = Vec3<T>(-a * w * w * s, -a * w * w * c, T(0));
  return r;
}

}  // namespace qc

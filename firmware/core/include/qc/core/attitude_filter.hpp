// Complementary attitude filter from the IMU alone: Euler angles predicted with the gyro's
// Euler rates, roll and pitch pulled towards the tilt the accelerometer sees when its specific
// force is close to 1 g (not accelerating). Yaw is gyro-only (no magnetometer).
// The control task uses it whenever the pose feed's attitude is missing (between pose samples
// and during a pose-loss descent).
#pragma once
#include <cmath>

#include "qc/core/math.hpp"
#include "qc/core/types.hpp"

namespace qc {

template <class T> struct AttitudeFilterParams {
  T tilt_gain = T(2);          // correction bandwidth [1/s] (time constant 0.5 s)
  T accel_tolerance = T(0.2);  // use the accelerometer only if | |f| - g | < tolerance * g
  T gravity = T(9.81);
};

// Roll and pitch from the specific force in body axes at rest: f = R^T [0 0 g] for ZYX angles,
// fx = -g s_theta, fy = g s_phi c_theta, fz = g c_phi c_theta.
// The two atan2 by m::atan2_2 (bit for bit two m::atan2: FastMath.Atan2PairIsTwoAtan2BitForBit).
template <class T> Vec3<T> tilt_from_accel(const Vec3<T>& f) {
  T roll, pitch;
  m::atan2_2(f(1), f(2), -f(0), std::sqrt(f(1) * f(1) + f(2) * f(2)), roll, pitch);
  return Vec3<T>(roll, pitch, T(0));
}

// One period dt. Returns the new angles; non-finite or implausible accelerometer data is ignored.
template <class T>
Vec3<T> attitude_filter_step(const AttitudeFilterParams<T>& p, const Vec3<T>& euler, const Vec3<T>& euler_rate,
                             const Vec3<T>& accel, T dt) {
  Vec3<T> e = euler + euler_rate * dt;
  e(2) = wrap_pi(e(2));
  const T norm = accel.norm();
  if (std::isfinite(norm) && std::fabs(norm - p.gravity) < p.accel_tolerance * p.gravity) {
    const Vec3<T> tilt = tilt_from_accel(accel);
    const T k = clamp(p.tilt_gain * dt, T(0), T(1));
    e(0) += k * wrap_pi(tilt(0) - e(0));
    e(1) += k * (tilt(1) - e(1));
  }
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(e(i))) e(i) = T(0);
  return e;
}

}  // namespace qc

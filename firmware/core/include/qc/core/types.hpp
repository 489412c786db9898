// Fixed-size vector types and the state/reference records the laws exchange.
#pragma once
#include <Eigen/Core>

namespace qc {

template <class T> using Vec3 = Eigen::Matrix<T, 3, 1>;
template <class T> using Vec4 = Eigen::Matrix<T, 4, 1>;
template <class T> using Mat4 = Eigen::Matrix<T, 4, 4>;

// The paper's state, Eq.(2): X1 = [phi theta psi | x y z], X2 = their rates (Euler rates).
template <class T> struct State {
  Vec3<T> euler = Vec3<T>::Zero();       // phi, theta, psi [rad]
  Vec3<T> euler_rate = Vec3<T>::Zero();  // phidot, thetadot, psidot [rad/s]
  Vec3<T> pos = Vec3<T>::Zero();         // x, y, z [m], z up
  Vec3<T> vel = Vec3<T>::Zero();         // [m/s]
};

// Position and yaw reference with the derivatives the laws feed forward.
template <class T> struct Reference {
  Vec3<T> pos = Vec3<T>::Zero();
  Vec3<T> vel = Vec3<T>::Zero();
  Vec3<T> acc = Vec3<T>::Zero();
  T yaw = T(0), yaw_rate = T(0), yaw_acc = T(0);
};

// Attitude reference (phi_d, theta_d from Eq.(39) through the command filter; psi_d direct).
template <class T> struct AttitudeReference {
  Vec3<T> angle = Vec3<T>::Zero();
  Vec3<T> rate = Vec3<T>::Zero();
  Vec3<T> acc = Vec3<T>::Zero();
};

}  // namespace qc

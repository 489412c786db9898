#include "qc/sim/plant.hpp"

#include <algorithm>
#include <cmath>

namespace qc::sim {

Plant::Plant(const Airframe<double>& af, ActuatorMode mode) : af_(af), mode_(mode) {}

void Plant::set_command(const std::array<double, 4>& u, const std::array<double, 4>& rotor_cmd) {
  u_cmd_ = u;
  for (int i = 0; i < 4; ++i) rotor_cmd_[i] = std::clamp(rotor_cmd[i], 0.0, af_.rotor_max);
  if (!(af_.motor_time_constant > 0.0)) x_.rotor = rotor_cmd_;  // no lag: speeds follow at once
}

PlantState plant_axpy(const PlantState& x, double h, const PlantState& k) {
  PlantState y;
  for (int i = 0; i < 3; ++i) {
    y.euler[i] = x.euler[i] + h * k.euler[i];
    y.rate[i] = x.rate[i] + h * k.rate[i];
    y.pos[i] = x.pos[i] + h * k.pos[i];
    y.vel[i] = x.vel[i] + h * k.vel[i];
  }
  for (int i = 0; i < 4; ++i) y.rotor[i] = x.rotor[i] + h * k.rotor[i];
  return y;
}

std::array<double, 4> Plant::applied_u(const PlantState& x) const {
  if (mode_ == ActuatorMode::Ideal) return u_cmd_;
  std::array<double, 4> w2;
  for (int i = 0; i < 4; ++i) {
    const double w = i == fault_rotor_ ? fault_speed_ : std::clamp(x.rotor[i], af_.rotor_min, af_.rotor_max);
    w2[i] = w * w;
  }
  const double lk = af_.arm * af_.kappa;
  return {lk * (w2[3] - w2[1]) / af_.Ix, lk * (w2[2] - w2[0]) / af_.Iy,
          af_.tau * (w2[1] + w2[3] - w2[0] - w2[2]) / af_.Iz,
          af_.kappa * (w2[0] + w2[1] + w2[2] + w2[3]) / af_.mass};
}

std::array<double, 3> Plant::body_rates() const {
  const double sf = std::sin(x_.euler[0]), cf = std::cos(x_.euler[0]);
  const double st = std::sin(x_.euler[1]), ct = std::cos(x_.euler[1]);
  const auto& r = x_.rate;
  return {r[0] - st * r[2], cf * r[1] + sf * ct * r[2], -sf * r[1] + cf * ct * r[2]};
}

std::array<double, 3> Plant::specific_force() const {
  const double cf = std::cos(x_.euler[0]), sf = std::sin(x_.euler[0]);
  const double ct = std::cos(x_.euler[1]), st = std::sin(x_.euler[1]);
  const double cp = std::cos(x_.euler[2]), sp = std::sin(x_.euler[2]);
  const double f[3] = {last_accel_[0], last_accel_[1], last_accel_[2] + af_.gravity};
  // Rows of R^T for R = Rz(psi) Ry(theta) Rx(phi).
  return {ct * cp * f[0] + ct * sp * f[1] - st * f[2],
          (sf * st * cp - cf * sp) * f[0] + (sf * st * sp + cf * cp) * f[1] + sf * ct * f[2],
          (cf * st * cp + sf * sp) * f[0] + (cf * st * sp - sf * cp) * f[1] + cf * ct * f[2]};
}

// Corrected Eq.(1) with Eq.(2)'s lumped disturbances added per channel.
PlantState Plant::derivative(const PlantState& x, const Disturbance& d) const {
  const std::array<double, 4> u = applied_u(x);
  const double Ix = af_.Ix, Iy = af_.Iy, Iz = af_.Iz, m = af_.mass;
  const auto& w = x.rate;
  PlantState dx;
  dx.euler = x.rate;
  dx.rate[0] = (Iy - Iz) / Ix * w[1] * w[2] - af_.J_phi / Ix * w[0] + u[0] + d[0];
  dx.rate[1] = (Iz - Ix) / Iy * w[0] * w[2] - af_.J_theta / Iy * w[1] + u[1] + d[1];
  dx.rate[2] = (Ix - Iy) / Iz * w[0] * w[1] - af_.J_psi / Iz * w[2] + u[2] + d[2];
  const double cf = std::cos(x.euler[0]), sf = std::sin(x.euler[0]);
  const double ct = std::cos(x.euler[1]), st = std::sin(x.euler[1]);
  const double cp = std::cos(x.euler[2]), sp = std::sin(x.euler[2]);
  dx.pos = x.vel;
  dx.vel[0] = (cf * st * cp + sf * sp) * u[3] - af_.J_x / m * x.vel[0] + d[3];
  dx.vel[1] = (cf * st * sp - sf * cp) * u[3] - af_.J_y / m * x.vel[1] + d[4];
  dx.vel[2] = cf * ct * u[3] - af_.gravity - af_.J_z / m * x.vel[2] + d[5];
  for (int i = 0; i < 4; ++i) {
    if (mode_ == ActuatorMode::Rotors && af_.motor_time_constant > 0.0)
      dx.rotor[i] = (rotor_cmd_[i] - x.rotor[i]) / af_.motor_time_constant;
    else
      dx.rotor[i] = 0.0;
  }
  return dx;
}

}  // namespace qc::sim

// The software plant: the corrected Eq.(1) integrated by RK4, with ideal or rotor actuators.
// Written independently of the core's model functions (only the Airframe data record is shared),
// so a transcription error in the controller's model shows up as a tracking error in the SIL.
#pragma once
#include <array>

#include "qc/core/model.hpp"

namespace qc::sim {

enum class ActuatorMode { Ideal, Rotors };

// 12 rigid-body states + 4 rotor speeds.
struct PlantState {
  std::array<double, 3> euler{}, rate{}, pos{}, vel{};  // rate = Euler rates
  std::array<double, 4> rotor{};                        // W1..W4 [rad/s]
};

using Disturbance = std::array<double, 6>;  // d1..d6 as in Eq.(2): added to the accelerations

class Plant {
 public:
  Plant(const Airframe<double>& af, ActuatorMode mode);

  // Ideal: U1..U4 applied directly. Rotors: rotor-speed commands through lag and limits.
  void set_command(const std::array<double, 4>& u, const std::array<double, 4>& rotor_cmd);
  // One RK4 step of length h; d(t) is sampled at the stage times.
  template <class DistFn> void step(double t, double h, const DistFn& d);

  const PlantState& state() const { return x_; }
  PlantState& mutable_state() { return x_; }
  // U1..U4 the actuators deliver in the current state.
  std::array<double, 4> applied_u(const PlantState& x) const;
  // Body rates p, q, r from the Euler rates (what a gyro measures).
  std::array<double, 3> body_rates() const;
  // Specific force in body axes (what an accelerometer measures), from the acceleration at the
  // start of the last step: R^T (a + [0 0 g]).
  std::array<double, 3> specific_force() const;
  const Airframe<double>& airframe() const { return af_; }
  // Actuator fault: rotor `index` (0..3) held at `speed` rad/s whatever it is commanded (-1: none).
  void set_rotor_fault(int index, double speed) { fault_rotor_ = index; fault_speed_ = speed; }

 private:
  PlantState derivative(const PlantState& x, const Disturbance& d) const;

  Airframe<double> af_;
  ActuatorMode mode_;
  std::array<double, 4> u_cmd_{}, rotor_cmd_{};
  int fault_rotor_ = -1;
  std::array<double, 3> last_accel_{};
  double fault_speed_ = 0;
  PlantState x_{};
};

PlantState plant_axpy(const PlantState& x, double h, const PlantState& k);

template <class DistFn> void Plant::step(double t, double h, const DistFn& d) {
  const PlantState k1 = derivative(x_, d(t));
  last_accel_ = k1.vel;
  const PlantState k2 = derivative(plant_axpy(x_, 0.5 * h, k1), d(t + 0.5 * h));
  const PlantState k3 = derivative(plant_axpy(x_, 0.5 * h, k2), d(t + 0.5 * h));
  const PlantState k4 = derivative(plant_axpy(x_, h, k3), d(t + h));
  PlantState sum = plant_axpy(k1, 2.0, k2);
  sum = plant_axpy(sum, 2.0, k3);
  sum = plant_axpy(sum, 1.0, k4);
  x_ = plant_axpy(x_, h / 6.0, sum);
}

}  // namespace qc::sim

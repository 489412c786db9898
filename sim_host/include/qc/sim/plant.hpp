// The software plant: the corrected Eq.(1) integrated by RK4, with ideal or rotor actuators.
// Written independently of the core's model functions (only the Airframe data record is shared),
// so a transcription error in the controller's model shows up as a tracking error in the SIL.
//
// Two implementations of the same RK4 step on the same equations:
//  * advance()/step(): the one the SIL runs. No libm call per step: the sines and cosines of the
//    Euler angles are carried with the state (at the RK4 stages as stage values of the states
//    (sin, cos)' = (cos, -sin) x rate; at the step's end by angle addition with a short Taylor
//    series of the increment, exact to ~1e-16; re-taken from libm every kTrigResyncSteps steps and
//    whenever the angles were changed from outside), the coefficients of Eq.(1) are precomputed
//    (multiplications instead of divisions), the linear motor lag is stepped in closed form, and
//    the disturbance comes from a table of the stage times (DisturbanceGrid). Two kernels, AVX2
//    (4 lanes, chosen at run time; built twice, for 16 and for AVX-512VL's 32 vector registers)
//    and SSE2 (2 lanes), run the same IEEE operations lane by lane and give identical results.
//  * step_reference(): the straightforward formulation (libm sin/cos of the angles at each of the
//    four stages, divisions, d(t) at each stage time), kept as the reference that
//    tests/sil/test_plant.cpp compares advance() against (and SilConfig::reference_plant).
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

// One disturbance sample laid out for Plant::advance: (d1, d2, d3, 0), (d4, d5, d6, 0).
struct alignas(32) StageDisturbance {
  double rot[4];
  double trans[4];
};
inline StageDisturbance stage_disturbance(const Disturbance& d) {
  return {{d[0], d[1], d[2], 0.0}, {d[3], d[4], d[5], 0.0}};
}
inline Disturbance disturbance_of(const StageDisturbance& s) {
  return {s.rot[0], s.rot[1], s.rot[2], s.trans[0], s.trans[1], s.trans[2]};
}

class Plant {
 public:
  // Steps between two libm evaluations of the carried sin/cos (bounds their rounding drift).
  static constexpr int kTrigResyncSteps = 256;

  Plant(const Airframe<double>& af, ActuatorMode mode);

  // Ideal: U1..U4 applied directly. Rotors: rotor-speed commands through lag and limits.
  void set_command(const std::array<double, 4>& u, const std::array<double, 4>& rotor_cmd);
  // One RK4 step of length h; d is sampled at t, t + h/2 (once, for stages 2 and 3) and t + h.
  template <class DistFn> void step(double t, double h, const DistFn& d);
  // n RK4 steps of length h. grid[m] is the disturbance at t0 + m h/2, m = 0..2n (stage 1 of
  // step j uses grid[2j], stages 2 and 3 grid[2j+1], stage 4 grid[2j+2]).
  void advance(double h, int n, const StageDisturbance* grid);
  // advance() on four-wide AVX2 vectors where the CPU has them (the default) or on SSE2 pairs;
  // returns whether AVX2 is used. Both agree with step_reference (tests/sil/test_plant.cpp).
  bool set_avx2(bool on);
  // Where AVX2 is used: run its build for AVX-512VL's 32 vector registers if the CPU has them
  // (the default; the same operations, so the same results). Returns whether that build is used.
  bool set_wide_registers(bool on) {
    wide_registers_ = on;
    set_avx2(avx2_);
    return avx512vl_;
  }
  // The reference formulation of one RK4 step (see the top of this file).
  template <class DistFn> void step_reference(double t, double h, const DistFn& d);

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
  // sin and cos of the three Euler angles, valid for the angles in `at`.
  struct Trig {
    double s[3], c[3];
    std::array<double, 3> at;
  };
  struct KernelSetup;
  KernelSetup kernel_setup(double h);
  void update_step_coefs(double h);
  template <bool kQuad> void advance_sse2(const KernelSetup& ks, int n, const StageDisturbance* grid);
  template <bool kQuad> void advance_avx2(const KernelSetup& ks, int n, const StageDisturbance* grid);
  template <bool kQuad> void advance_avx512vl(const KernelSetup& ks, int n, const StageDisturbance* grid);
  template <bool kQuad> void advance4(const KernelSetup& ks, int n, const StageDisturbance* grid);
  void resync_trig();
  void store_trig(const double s[3], const double c[3]);  // the cache, valid for x_.euler
  bool trig_valid() const { return trig_.at == x_.euler; }
  void current_trig(double s[3], double c[3]) const;  // cache if valid, libm otherwise
  PlantState derivative_reference(const PlantState& x, const Disturbance& d) const;

  Airframe<double> af_;
  ActuatorMode mode_;
  std::array<double, 4> u_cmd_{}, rotor_cmd_{};
  int fault_rotor_ = -1;
  std::array<double, 3> last_accel_{};
  double fault_speed_ = 0;
  PlantState x_{};
  // Precomputed coefficients of Eq.(1) (advance() only).
  double gyro_[3], damp_rate_[3], damp_vel_[3];  // a1, a3, a5; a2, a4, a6; a7, a8, a9
  double u_roll_, u_pitch_, u_yaw_, u_thrust_;   // l kappa/Ix, l kappa/Iy, tau/Iz, kappa/m
  double inv_motor_tc_ = 0;                      // 1/motor_time_constant (0: no lag)
  Trig trig_{};
  // h/2, h/6 and the lag's RK4 stage fractions (KernelSetup) for the last h (0: none yet).
  struct StepCoefs {
    double h = 0, hh = 0, h6 = 0, g2 = 1, g3 = 1, g4 = 1, gr = 1;
    bool in_unit = true;  // all four fractions in [0, 1]
  } coefs_;
  int steps_since_sync_ = kTrigResyncSteps;
  bool avx2_ = false;
  bool avx512vl_ = false;       // the AVX2 kernel built for AVX-512VL's 32 registers
  bool wide_registers_ = true;  // allow that build (set_wide_registers)
};

PlantState plant_axpy(const PlantState& x, double h, const PlantState& k);

template <class DistFn> void Plant::step(double t, double h, const DistFn& d) {
  const StageDisturbance grid[3] = {stage_disturbance(d(t)), stage_disturbance(d(t + 0.5 * h)),
                                    stage_disturbance(d(t + h))};
  advance(h, 1, grid);
}

template <class DistFn> void Plant::step_reference(double t, double h, const DistFn& d) {
  const PlantState k1 = derivative_reference(x_, d(t));
  last_accel_ = k1.vel;
  const PlantState k2 = derivative_reference(plant_axpy(x_, 0.5 * h, k1), d(t + 0.5 * h));
  const PlantState k3 = derivative_reference(plant_axpy(x_, 0.5 * h, k2), d(t + 0.5 * h));
  const PlantState k4 = derivative_reference(plant_axpy(x_, h, k3), d(t + h));
  PlantState sum = plant_axpy(k1, 2.0, k2);
  sum = plant_axpy(sum, 2.0, k3);
  sum = plant_axpy(sum, 1.0, k4);
  x_ = plant_axpy(x_, h / 6.0, sum);
}

}  // namespace qc::sim

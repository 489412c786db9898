// The paper's three scenarios (Sec. 4.2) as disturbance and noise models.
//   1: no disturbance.  2: the paper's d1..d6.  3: scenario 2 + seeded Gaussian random
//   disturbance (held for 10 ms, i.e. band-limited) + Gaussian measurement noise.
#pragma once
#include <cstdint>
#include <vector>

#include "qc/sim/plant.hpp"

namespace qc::sim {

struct NoiseSigmas {
  double angle = 0, gyro = 0, pos = 0, vel = 0;  // [rad], [rad/s], [m], [m/s]
  double accel = 0;                              // [m/s^2]
};

struct ScenarioSpec {
  int id = 2;
  bool paper_disturbance = true;
  double disturbance_scale = 1.0;  // multiplies every disturbance (fault injection: x2)
  double random_sigma_att = 0;  // [rad/s^2]
  double random_sigma_pos = 0;  // [m/s^2]
  double random_hold_s = 0.01;
  NoiseSigmas noise{};
};

ScenarioSpec scenario_spec(int id);  // id in 1..3

class DisturbanceModel {
 public:
  DisturbanceModel(const ScenarioSpec& spec, double duration_s, std::uint64_t seed);
  Disturbance operator()(double t) const;
  static Disturbance paper(double t);  // scenario 2's d1..d6

 private:
  ScenarioSpec spec_;
  std::vector<Disturbance> random_;  // one sample per hold interval
};

}  // namespace qc::sim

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
  const ScenarioSpec& spec() const { return spec_; }
  // The random part alone (zero outside scenario 3), unscaled.
  bool has_random() const { return !random_.empty(); }
  const Disturbance& random_at(double t) const;

 private:
  ScenarioSpec spec_;
  std::vector<Disturbance> random_;  // one sample per hold interval
};

// A DisturbanceModel sampled at the RK4 stage times of one control period, for Plant::advance:
// fill(t) returns d at t + m h/2, m = 0..2n, equal to the model's operator() at those times
// except for rounding: the three sines of paper() (w = 1, 0.1, 0.5) come from sin, cos of w t by
// angle addition with tabulated sin, cos of w m h/2; sin, cos of w t are carried from one call to
// the next the same way and re-taken from libm every kResyncFills calls and whenever t is not the
// previous call's t + n h (to 1e-6 h); the random part is indexed with the same time expressions as
// the stage times of the reference step (t + j h + h/2, t + j h + h), so no stage can land in a
// different hold interval. The returned table is the grid's own buffer (the same pointer every
// call): the next fill overwrites it.
class DisturbanceGrid {
 public:
  static constexpr int kResyncFills = 64;
  DisturbanceGrid(const DisturbanceModel& model, double h, int n);
  const StageDisturbance* fill(double t);
  int size() const { return 2 * n_ + 1; }
  // The sines on four-wide AVX2 vectors where the CPU has them (the default) or on SSE2 pairs:
  // the same operations, the same values. Returns whether AVX2 is used.
  bool set_avx2(bool on);

 private:
  void sync(double t);
  const DisturbanceModel& model_;
  double h_;
  int n_;
  std::vector<StageDisturbance> d_;
  double ps_[3] = {0, 0, 0}, pc_[3] = {1, 1, 1};  // sin, cos of w t at this call's t
  struct Rotation {
    double c[4], s[4];  // [3] = 0 (the AVX2 fill's fourth lane)
  };
  void fill_paper_sse2();
  void fill_paper_avx2();
  bool avx2_ = false;
  std::vector<Rotation> rot_;  // cos, sin of w m h/2 (libm), m = 0..2n
  double next_t_ = 0;                              // t of a continuing call
  int fills_since_sync_ = kResyncFills;
};

}  // namespace qc::sim

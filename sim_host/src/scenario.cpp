#include "qc/sim/scenario.hpp"

#include <cmath>
#include <random>
#include <stdexcept>

namespace qc::sim {

ScenarioSpec scenario_spec(int id) {
  ScenarioSpec s;
  s.id = id;
  switch (id) {
    case 1:
      s.paper_disturbance = false;
      break;
    case 2:
      break;
    case 3:
      s.random_sigma_att = 0.3;
      s.random_sigma_pos = 0.3;
      s.noise = NoiseSigmas{1e-3, 5e-3, 2e-3, 5e-3, 0.05};
      break;
    default:
      throw std::invalid_argument("scenario must be 1, 2 or 3");
  }
  return s;
}

DisturbanceModel::DisturbanceModel(const ScenarioSpec& spec, double duration_s, std::uint64_t seed)
    : spec_(spec) {
  if (spec.random_sigma_att <= 0 && spec.random_sigma_pos <= 0) return;
  std::mt19937_64 rng(seed ^ 0x5eedd157u);
  std::normal_distribution<double> n(0.0, 1.0);
  const auto count = static_cast<std::size_t>(duration_s / spec.random_hold_s) + 2;
  random_.resize(count);
  for (auto& d : random_)
    for (int i = 0; i < 6; ++i) d[i] = n(rng) * (i < 3 ? spec.random_sigma_att : spec.random_sigma_pos);
}

Disturbance DisturbanceModel::paper(double t) {
  const double slow = std::sin(0.1 * t), half = 1.5 + 1.5 * std::sin(0.5 * t);
  return {2.5 * std::sin(t), slow, slow, half, half, 1.5};
}

Disturbance DisturbanceModel::operator()(double t) const {
  Disturbance d{};
  if (spec_.paper_disturbance) d = paper(t);
  if (!random_.empty()) {
    auto k = static_cast<std::size_t>(std::max(t, 0.0) / spec_.random_hold_s);
    if (k >= random_.size()) k = random_.size() - 1;
    for (int i = 0; i < 6; ++i) d[i] += random_[k][i];
  }
  for (double& v : d) v *= spec_.disturbance_scale;
  return d;
}

}  // namespace qc::sim

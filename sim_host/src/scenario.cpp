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

const Disturbance& DisturbanceModel::random_at(double t) const {
  auto k = static_cast<std::size_t>(std::max(t, 0.0) / spec_.random_hold_s);
  if (k >= random_.size()) k = random_.size() - 1;
  return random_[k];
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

namespace {
constexpr double kOmega[3] = {1.0, 0.1, 0.5};  // the frequencies of paper(): sin t, sin 0.1t, sin 0.5t
}  // namespace

DisturbanceGrid::DisturbanceGrid(const DisturbanceModel& model, double h, int n)
    : model_(model), h_(h), n_(n), d_(static_cast<std::size_t>(2 * n + 1)) {
  for (int i = 0; i < 3; ++i) {
    rs_[i] = std::sin(kOmega[i] * (0.5 * h));
    rc_[i] = std::cos(kOmega[i] * (0.5 * h));
  }
}

void DisturbanceGrid::sync(double t) {
  // The same arguments as paper(): t, 0.1 * t, 0.5 * t.
  const double a[3] = {t, 0.1 * t, 0.5 * t};
  for (int i = 0; i < 3; ++i) {
    ps_[i] = std::sin(a[i]);
    pc_[i] = std::cos(a[i]);
  }
  fills_since_sync_ = 0;
}

const Disturbance* DisturbanceGrid::fill(double t) {
  const ScenarioSpec& spec = model_.spec();
  if (spec.paper_disturbance && (fills_since_sync_ >= kResyncFills || !(std::fabs(t - next_t_) <= 1e-6 * h_))) sync(t);
  ++fills_since_sync_;
  const double scale = spec.disturbance_scale;
  const bool random = model_.has_random();
  for (int m = 0; m <= 2 * n_; ++m) {
    Disturbance d{};
    if (spec.paper_disturbance) {
      if (m > 0)
        for (int i = 0; i < 3; ++i) {
          const double s = ps_[i] * rc_[i] + pc_[i] * rs_[i];
          pc_[i] = pc_[i] * rc_[i] - ps_[i] * rs_[i];
          ps_[i] = s;
        }
      const double slow = ps_[1], half = 1.5 + 1.5 * ps_[2];
      d = {2.5 * ps_[0], slow, slow, half, half, 1.5};
    }
    if (random) {
      // m = 0: t; m = 2j + 1: t + j h + h/2; m = 2j + 2: t + j h + h (as in the reference step).
      const int j = (m - 1) / 2;
      const double tau = m == 0 ? t : (m % 2 ? (t + j * h_) + 0.5 * h_ : (t + j * h_) + h_);
      const Disturbance& r = model_.random_at(tau);
      for (int i = 0; i < 6; ++i) d[i] += r[i];
    }
    for (double& v : d) v *= scale;
    d_[static_cast<std::size_t>(m)] = d;
  }
  next_t_ = t + n_ * h_;
  return d_.data();
}

}  // namespace qc::sim

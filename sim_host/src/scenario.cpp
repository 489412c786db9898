#include "qc/sim/scenario.hpp"

#include <cmath>
#include <random>
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif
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
  rot_.resize(d_.size());
  for (std::size_t m = 0; m < d_.size(); ++m) {
    for (int i = 0; i < 3; ++i) {
      rot_[m].c[i] = std::cos(kOmega[i] * (double(m) * 0.5 * h));
      rot_[m].s[i] = std::sin(kOmega[i] * (double(m) * 0.5 * h));
    }
    rot_[m].c[3] = rot_[m].s[3] = 0.0;
  }
  set_avx2(true);
}

bool DisturbanceGrid::set_avx2(bool on) {
#if defined(__x86_64__) && defined(__GNUC__)
  avx2_ = on && __builtin_cpu_supports("avx2");
#else
  (void)on;
#endif
  return avx2_;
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

// paper() at the 2n + 1 stage times from the phasors at t:
// sin(w (t + m h/2)) = sin(w t) cos(w m h/2) + cos(w t) sin(w m h/2).
// Pairs (sin t, sin 0.1t) on SSE2 lanes (GCC/clang vector extension; element-wise IEEE).
void DisturbanceGrid::fill_paper_sse2() {
  using v2 = double __attribute__((vector_size(16)));
  const v2 S01 = {ps_[0], ps_[1]}, C01 = {pc_[0], pc_[1]}, K = {2.5, 1.0}, T23 = {1.5, 0.0};
  const double s2 = ps_[2], c2 = pc_[2];
  const Rotation* r = rot_.data();
  StageDisturbance* d = d_.data();
  for (std::size_t m = 0; m < d_.size(); ++m) {
    const v2 sn = S01 * v2{r[m].c[0], r[m].c[1]} + C01 * v2{r[m].s[0], r[m].s[1]};  // (sin t, slow)
    const double half = 1.5 + 1.5 * (s2 * r[m].c[2] + c2 * r[m].s[2]);
    const v2 rot01 = sn * K, rot23 = {sn[1], 0.0}, tr01 = {half, half};  // 2.5 sin t, slow, slow, 0
    __builtin_memcpy(d[m].rot, &rot01, sizeof rot01);
    __builtin_memcpy(d[m].rot + 2, &rot23, sizeof rot23);
    __builtin_memcpy(d[m].trans, &tr01, sizeof tr01);
    __builtin_memcpy(d[m].trans + 2, &T23, sizeof T23);
  }
}

#if defined(__x86_64__) && defined(__GNUC__)
// The same on four lanes (sin t, sin 0.1t, sin 0.5t, 0), the same operations lane by lane, so the
// same values: 2.5 sin t, 1 x slow, slow and 0 x 0 = +0; 1.5 + 1.5 x, 1.5 + 0 x = 1.5, 0 + 0 x = +0.
__attribute__((target("avx2"))) void DisturbanceGrid::fill_paper_avx2() {
  using v4 = double __attribute__((vector_size(32)));
  const v4 S = {ps_[0], ps_[1], ps_[2], 0.0}, C = {pc_[0], pc_[1], pc_[2], 0.0};
  const v4 K = {2.5, 1.0, 1.0, 0.0}, A = {1.5, 1.5, 1.5, 0.0}, B = {1.5, 1.5, 0.0, 0.0};
  const Rotation* r = rot_.data();
  StageDisturbance* d = d_.data();
  for (std::size_t m = 0; m < d_.size(); ++m) {
    const v4 sn = S * v4(_mm256_loadu_pd(r[m].c)) + C * v4(_mm256_loadu_pd(r[m].s));
    const v4 rot = __builtin_shufflevector(sn, sn, 0, 1, 1, 3) * K;
    const v4 trans = A + B * __builtin_shufflevector(sn, sn, 2, 2, 2, 2);
    _mm256_store_pd(d[m].rot, rot);
    _mm256_store_pd(d[m].trans, trans);
  }
}
#else
void DisturbanceGrid::fill_paper_avx2() { fill_paper_sse2(); }
#endif

const StageDisturbance* DisturbanceGrid::fill(double t) {
  const ScenarioSpec& spec = model_.spec();
  const auto count = static_cast<std::size_t>(2 * n_ + 1);
  if (spec.paper_disturbance) {
    if (fills_since_sync_ >= kResyncFills || !(std::fabs(t - next_t_) <= 1e-6 * h_)) sync(t);
    ++fills_since_sync_;
    if (avx2_)
      fill_paper_avx2();
    else
      fill_paper_sse2();
    // The phasors at the last sample: the next call's start.
    const Rotation& e = rot_[count - 1];
    for (int i = 0; i < 3; ++i) {
      const double s = ps_[i] * e.c[i] + pc_[i] * e.s[i];
      pc_[i] = pc_[i] * e.c[i] - ps_[i] * e.s[i];
      ps_[i] = s;
    }
  } else {
    for (auto& d : d_) d = StageDisturbance{};
  }
  if (model_.has_random())
    for (std::size_t m = 0; m < count; ++m) {
      // m = 0: t; m = 2j + 1: t + j h + h/2; m = 2j + 2: t + j h + h (as in the reference step).
      const int j = (int(m) - 1) / 2;
      const double tau = m == 0 ? t : (m % 2 ? (t + j * h_) + 0.5 * h_ : (t + j * h_) + h_);
      const Disturbance& r = model_.random_at(tau);
      for (int i = 0; i < 3; ++i) {
        d_[m].rot[i] += r[i];
        d_[m].trans[i] += r[i + 3];
      }
    }
  const double scale = spec.disturbance_scale;
  if (scale != 1.0)  // (x * 1 is x: skipping it changes nothing)
    for (auto& d : d_)
      for (int i = 0; i < 3; ++i) {
        d.rot[i] *= scale;
        d.trans[i] *= scale;
      }
  next_t_ = t + n_ * h_;
  return d_.data();
}

}  // namespace qc::sim

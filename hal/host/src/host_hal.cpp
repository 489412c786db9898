#include "qc/hal/host/host_hal.hpp"

#include <limits>

namespace qc::hal {

HostHal::HostHal(const sim::Plant& plant, const sim::NoiseSigmas& noise, double tick_period_s,
                 std::uint64_t seed, std::uint32_t pose_divider)
    : plant_(plant), noise_(noise), period_(tick_period_s),
      pose_divider_(pose_divider == 0 ? 1 : pose_divider), rng_(seed) {}

std::uint64_t HostHal::micros() { return static_cast<std::uint64_t>(double(tick_) * period_ * 1e6); }

// The callers test sigma > 0 first (no call per sample without noise); the same values and the
// same random draws as calling it unconditionally.
float HostHal::noisy(double value, double sigma) {
  return static_cast<float>(sigma > 0 ? value + sigma * normal_(rng_) : value);
}

void HostHal::read_imu(ImuSample& out) {
  const auto pqr = plant_.body_rates();
  const auto f = plant_.specific_force();
  out.t_us = micros();
  for (int i = 0; i < 3; ++i) {
    out.gyro[i] = noise_.gyro > 0 ? noisy(pqr[i], noise_.gyro) : static_cast<float>(pqr[i]);
    out.accel[i] = noise_.accel > 0 ? noisy(f[i], noise_.accel) : static_cast<float>(f[i]);
  }
  out.fresh = true;
  if (!fault_.active(now_s())) return;
  if (fault_.kind == sim::FaultKind::ImuNan) {
    out.gyro[0] = std::numeric_limits<float>::quiet_NaN();
    out.gyro[1] = std::numeric_limits<float>::infinity();
  } else if (fault_.kind == sim::FaultKind::ImuFrozen) {
    if (!frozen_taken_)
      for (int i = 0; i < 3; ++i) frozen_gyro_[i] = out.gyro[i];
    frozen_taken_ = true;
    for (int i = 0; i < 3; ++i) out.gyro[i] = frozen_gyro_[i];
  }
}

void HostHal::read_pose(PoseSample& out) {
  out.fresh = tick_ % pose_divider_ == 0;
  if (fault_.kind == sim::FaultKind::PoseStale && fault_.active(now_s())) out.fresh = false;
  if (!out.fresh) return;
  const sim::PlantState& x = plant_.state();
  out.t_us = micros();
  for (int i = 0; i < 3; ++i) {
    out.pos[i] = noise_.pos > 0 ? noisy(x.pos[i], noise_.pos) : static_cast<float>(x.pos[i]);
    out.vel[i] = noise_.vel > 0 ? noisy(x.vel[i], noise_.vel) : static_cast<float>(x.vel[i]);
    out.euler[i] = noise_.angle > 0 ? noisy(x.euler[i], noise_.angle) : static_cast<float>(x.euler[i]);
  }
  if (fault_.kind == sim::FaultKind::PoseJump && fault_.active(now_s())) out.pos[0] += 3.0f;
}

}  // namespace qc::hal

#include "pil_hal.hpp"

#include "qc/hal/stm32f4/clock.hpp"

namespace qc::pil {

std::uint64_t PilHal::micros() { return static_cast<std::uint64_t>(double(tick_) * period_ * 1e6); }

std::uint32_t PilHal::cycle_count() { return hal::stm32f4::dwt_cycles(); }

void PilHal::read_imu(hal::ImuSample& out) {
  const auto pqr = plant_.body_rates();
  out.t_us = micros();
  for (int i = 0; i < 3; ++i) {
    out.gyro[i] = static_cast<float>(pqr[i]);
    out.accel[i] = 0.0f;
  }
  out.fresh = true;
}

void PilHal::read_pose(hal::PoseSample& out) {
  out.fresh = true;
  const sim::PlantState& x = plant_.state();
  out.t_us = micros();
  for (int i = 0; i < 3; ++i) {
    out.pos[i] = static_cast<float>(x.pos[i]);
    out.vel[i] = static_cast<float>(x.vel[i]);
    out.euler[i] = static_cast<float>(x.euler[i]);
  }
}

}  // namespace qc::pil

// ICM-42688-P output data rate for a control rate (bits 3:0 of GYRO_CONFIG0 0x4F and
// ACCEL_CONFIG0 0x50, datasheet DS-000347; low-noise mode). Pure: tested on the host.
#pragma once
#include <cstdint>

namespace qc::hal::stm32f4::icm42688 {

// The slowest ODR of 1, 2, 4, 8, 16 or 32 kHz that is at least rate_hz, so the inner loop sees
// a new gyro sample every tick (a 16 kHz loop on a 1 kHz ODR would hold each sample 16 ticks).
// Codes: 1 kHz 0x06, 2 kHz 0x05, 4 kHz 0x04, 8 kHz 0x03, 16 kHz 0x02, 32 kHz 0x01; rates above
// 32 kHz get 32 kHz.
constexpr std::uint8_t odr_code(std::uint32_t rate_hz) {
  std::uint8_t code = 0x06;
  for (std::uint32_t odr = 1000; odr < rate_hz && code > 0x01; odr *= 2) --code;
  return code;
}

constexpr std::uint32_t odr_hz(std::uint8_t code) { return 1000u << (0x06 - code); }  // codes 0x01..0x06

}  // namespace qc::hal::stm32f4::icm42688

// CRC-16/CCITT-FALSE: poly 0x1021, init 0xFFFF, no reflection, no final xor.
// Check value: crc16_ccitt("123456789") == 0x29B1. Pure, host-testable.
#pragma once
#include <cstddef>
#include <cstdint>

namespace qc::hal::stm32f4 {

constexpr std::uint16_t crc16_ccitt_update(std::uint16_t crc, std::uint8_t byte) {
  crc = std::uint16_t(crc ^ (std::uint16_t(byte) << 8));
  for (int i = 0; i < 8; ++i)
    crc = (crc & 0x8000u) ? std::uint16_t((crc << 1) ^ 0x1021u) : std::uint16_t(crc << 1);
  return crc;
}

constexpr std::uint16_t crc16_ccitt(const std::uint8_t* data, std::size_t n, std::uint16_t crc = 0xFFFF) {
  for (std::size_t i = 0; i < n; ++i) crc = crc16_ccitt_update(crc, data[i]);
  return crc;
}

}  // namespace qc::hal::stm32f4

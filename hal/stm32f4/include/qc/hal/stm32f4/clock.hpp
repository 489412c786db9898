// Clock tree: HSE 8 MHz -> PLL (M 8, N 336, P 2, Q 7) -> SYSCLK 168 MHz, AHB 168, APB1 42
// (timers 84), APB2 84 (timers 168), USB/SDIO 48 MHz; flash 5 wait states + ART (prefetch,
// I- and D-cache). Every ready-flag wait is bounded; on a timeout the tree falls back
// (HSE -> PLL from HSI -> raw HSI 16 MHz) and the fault is recorded in ClockInfo::faults.
#pragma once
#include <cstdint>

namespace qc::hal::stm32f4 {

enum ClockFault : std::uint32_t {
  kClockHseTimeout = 1u << 0,   // HSERDY never set: PLL fed from HSI instead
  kClockPllTimeout = 1u << 1,   // PLLRDY never set: running from raw HSI
  kClockSwsTimeout = 1u << 2,   // SWS did not report the requested source
  kClockVosTimeout = 1u << 3,   // (reserved) regulator scale not confirmed
};

struct ClockInfo {
  std::uint32_t sysclk_hz = 16000000;
  std::uint32_t apb1_hz = 16000000, apb2_hz = 16000000;
  std::uint32_t apb1_timer_hz = 16000000, apb2_timer_hz = 16000000;
  std::uint32_t faults = 0;  // ClockFault bits
  bool from_hse = false;
};

// Bounded spin: number of register polls before a wait gives up (~10 ms at 16 MHz HSI).
constexpr std::uint32_t kClockWaitPolls = 50000;

ClockInfo clock_init();
void dwt_init();  // enable DWT->CYCCNT (reads 0 under QEMU)
std::uint32_t dwt_cycles();

}  // namespace qc::hal::stm32f4

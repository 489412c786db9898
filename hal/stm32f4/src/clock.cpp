#include "qc/hal/stm32f4/clock.hpp"

#include "qc/hal/stm32f4/regs.hpp"

namespace qc::hal::stm32f4 {
namespace {

bool wait_set(std::uint32_t addr, std::uint32_t mask, std::uint32_t value) {
  for (std::uint32_t i = 0; i < kClockWaitPolls; ++i)
    if ((reg(addr) & mask) == value) return true;
  return false;
}

}  // namespace

ClockInfo clock_init() {
  ClockInfo ci;
  // Running from HSI (reset state). Regulator scale 1 for 168 MHz.
  reg(RCC + rcc::APB1ENR) |= rcc::PWREN;
  reg(PWR + pwr::CR) |= pwr::VOS;

  reg(RCC + rcc::CR) |= rcc::HSEON;
  ci.from_hse = wait_set(RCC + rcc::CR, rcc::HSERDY, rcc::HSERDY);
  if (!ci.from_hse) {
    ci.faults |= kClockHseTimeout;
    reg(RCC + rcc::CR) &= ~rcc::HSEON;
  }

  // PLL: VCO in = 1 MHz (HSE / 8 or HSI / 16), VCO = 336 MHz, SYSCLK = /2, 48 MHz = /7.
  reg(RCC + rcc::CR) &= ~rcc::PLLON;
  reg(RCC + rcc::PLLCFGR) = rcc::pllcfgr(ci.from_hse ? 8 : 16, 336, 2, 7) | (ci.from_hse ? rcc::PLLSRC_HSE : 0u);
  reg(RCC + rcc::CR) |= rcc::PLLON;
  const bool pll = wait_set(RCC + rcc::CR, rcc::PLLRDY, rcc::PLLRDY);
  if (!pll) {
    ci.faults |= kClockPllTimeout;
    reg(RCC + rcc::CR) &= ~rcc::PLLON;
    // Stay on HSI 16 MHz, all buses /1; flash 0 WS is enough but keep the caches on.
    reg(FLASH_IF + flash::ACR) = flash::PRFTEN | flash::ICEN | flash::DCEN;
    ci.from_hse = false;
    return ci;
  }

  // Flash: 5 WS at 168 MHz / 2.7-3.6 V (RM0090 Table 10); reset then enable the ART caches.
  reg(FLASH_IF + flash::ACR) = flash::ICRST | flash::DCRST;
  reg(FLASH_IF + flash::ACR) = 5u | flash::PRFTEN | flash::ICEN | flash::DCEN;
  (void)wait_set(FLASH_IF + flash::ACR, flash::LATENCY_MASK, 5u);

  std::uint32_t cfgr = reg(RCC + rcc::CFGR);
  cfgr &= ~(rcc::SW_MASK | (0xFu << 4) | (7u << 10) | (7u << 13));
  cfgr |= rcc::HPRE_DIV1 | rcc::PPRE1_DIV4 | rcc::PPRE2_DIV2;
  reg(RCC + rcc::CFGR) = cfgr;
  reg(RCC + rcc::CFGR) = cfgr | rcc::SW_PLL;
  if (!wait_set(RCC + rcc::CFGR, rcc::SWS_MASK, rcc::SWS_PLL)) {
    ci.faults |= kClockSwsTimeout;
    reg(RCC + rcc::CFGR) = cfgr | rcc::SW_HSI;  // back to HSI; the prescalers stay
    ci.sysclk_hz = HSI_HZ;
    ci.apb1_hz = HSI_HZ / 4;
    ci.apb2_hz = HSI_HZ / 2;
  } else {
    ci.sysclk_hz = SYSCLK_HZ;
    ci.apb1_hz = APB1_HZ;
    ci.apb2_hz = APB2_HZ;
  }
  ci.apb1_timer_hz = 2 * ci.apb1_hz;
  ci.apb2_timer_hz = 2 * ci.apb2_hz;
  return ci;
}

void dwt_init() {
  reg(dwt::DEMCR) |= dwt::DEMCR_TRCENA;
  reg(dwt::LAR) = 0xC5ACCE55;  // unlock (needed on some M4 parts, harmless otherwise)
  reg(dwt::CYCCNT) = 0;
  reg(dwt::CTRL) |= dwt::CTRL_CYCCNTENA;
}

std::uint32_t dwt_cycles() { return reg(dwt::CYCCNT); }

}  // namespace qc::hal::stm32f4

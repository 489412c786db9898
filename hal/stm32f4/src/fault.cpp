#include "qc/hal/stm32f4/fault.hpp"

#include "qc/hal/stm32f4/regs.hpp"

namespace qc::hal::stm32f4 {

__attribute__((section(".noinit"))) FaultRecord g_fault_record;

void fault_enter(FaultKind kind, const std::uint32_t* frame) {
  motors_emergency_stop();
  FaultRecord& r = g_fault_record;
  if (r.magic != FaultRecord::kMagic) {
    r.magic = FaultRecord::kMagic;
    r.count = 0;
  }
  ++r.count;
  r.kind = kind;
  r.cfsr = reg(scb::CFSR);
  r.hfsr = reg(scb::HFSR);
  r.mmfar = reg(scb::MMFAR);
  r.bfar = reg(scb::BFAR);
  r.pc = frame ? frame[6] : 0;
  r.lr = frame ? frame[5] : 0;
  r.psr = frame ? frame[7] : 0;
  std::uint32_t ipsr;
  __asm__ volatile("mrs %0, ipsr" : "=r"(ipsr));
  r.ipsr = ipsr;
  // The IWDG (if started) resets us; without it, spin with the motors off.
  for (;;) __asm__ volatile("" ::: "memory");
}

bool fault_boot_check() {
  FaultRecord& r = g_fault_record;
  const std::uint32_t csr = reg(RCC + rcc::CSR);
  reg(RCC + rcc::CSR) |= rcc::RMVF;
  if (r.magic != FaultRecord::kMagic) {  // power-on: RAM content is random
    r = FaultRecord{};
    r.magic = FaultRecord::kMagic;
  }
  r.reset_csr = csr;
  return r.count > 0 || (csr & rcc::IWDGRSTF) != 0;
}

void fault_clear() {
  g_fault_record = FaultRecord{};
  g_fault_record.magic = FaultRecord::kMagic;
}

}  // namespace qc::hal::stm32f4

// Fault capture: the handlers cut the motors first, then record what happened in a
// .noinit struct that survives the following (watchdog) reset, then wait for the IWDG.
#pragma once
#include <cstdint>

namespace qc::hal::stm32f4 {

enum class FaultKind : std::uint32_t { None = 0, Nmi = 1, HardFault = 2, MemManage = 3, BusFault = 4,
                                       UsageFault = 5, UnexpectedIrq = 6, PureVirtual = 7, HeapUse = 8 };

struct FaultRecord {
  static constexpr std::uint32_t kMagic = 0xFA017EC0;
  std::uint32_t magic;
  FaultKind kind;
  std::uint32_t count;        // faults since the record was last cleared
  std::uint32_t cfsr, hfsr, mmfar, bfar;
  std::uint32_t pc, lr, psr;  // from the stacked exception frame
  std::uint32_t ipsr;         // active exception number
  std::uint32_t reset_csr;    // RCC_CSR at the boot after (watchdog flag etc.)
};

extern FaultRecord g_fault_record;  // in .noinit

// Called from the exception handlers with the stacked frame (r0-r3, r12, lr, pc, xpsr).
[[noreturn]] void fault_enter(FaultKind kind, const std::uint32_t* frame);
// At boot: validate the record, latch RCC_CSR, clear the reset flags. True if a fault was
// recorded before this boot (the arming state machine then stays Locked).
bool fault_boot_check();
void fault_clear();

// Force every motor output low (timer outputs off, pins as GPIO low). Safe from any context.
void motors_emergency_stop();

}  // namespace qc::hal::stm32f4

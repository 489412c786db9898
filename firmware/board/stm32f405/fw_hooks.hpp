// Optional per-tick hook of the flight image (weak, absent in qc_fw): the QEMU smoke image
// (qemu_smoke.cpp) defines it to report the board state over semihosting and exit.
#pragma once
#include <cstdint>

#include "qc/app/control_task.hpp"
#include "qc/hal/stm32f4/board_hal.hpp"

struct FwTickInfo {
  std::uint32_t ticks, overruns, max_cycles;
  const qc::hal::stm32f4::Stm32Hal* hal;
  const qc::app::ControlTask<float>* task;
  qc::hal::stm32f4::ClockInfo clock;
};

extern "C" void qc_fw_tick_hook(const FwTickInfo& info) __attribute__((weak));

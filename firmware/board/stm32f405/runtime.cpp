// Freestanding C++ runtime pieces, and the heap poison.
// No heap: the link wraps malloc/free/realloc/calloc/_sbrk/operator new (see
// cmake/Stm32Firmware.cmake) to undefined __wrap_* symbols, so any use fails the link; the
// definitions below only cover what the compiler references implicitly without allocating.
#include <cstddef>
#include <cstdint>

#include "qc/hal/stm32f4/fault.hpp"

using qc::hal::stm32f4::FaultKind;
using qc::hal::stm32f4::fault_enter;

extern "C" {
// Static objects are never destroyed (main never returns): registering a destructor is a no-op.
int __cxa_atexit(void (*)(void*), void*, void*) { return 0; }
int atexit(void (*)()) { return 0; }
void __cxa_pure_virtual() { fault_enter(FaultKind::PureVirtual, nullptr); }
}

// Virtual destructors of the HAL classes reference the sized/unsized deleting operator delete
// even though nothing is ever heap-allocated; define them so libstdc++'s (-> free) are not pulled.
void operator delete(void*) noexcept { fault_enter(FaultKind::HeapUse, nullptr); }
void operator delete(void*, std::size_t) noexcept { fault_enter(FaultKind::HeapUse, nullptr); }

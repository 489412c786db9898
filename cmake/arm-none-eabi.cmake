# Toolchain file: GNU Arm Embedded (arm-none-eabi-gcc) for the STM32F405 (Cortex-M4F, hard float).
# Used by the `stm32f405` preset and by the host build's PIL ExternalProject.
# QC_ARM_TOOLCHAIN_DIR (cache/env) may point at a toolchain's bin/ directory; default: PATH.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)

if(NOT QC_ARM_TOOLCHAIN_DIR AND DEFINED ENV{QC_ARM_TOOLCHAIN_DIR})
  set(QC_ARM_TOOLCHAIN_DIR "$ENV{QC_ARM_TOOLCHAIN_DIR}")
endif()
set(QC_ARM_TOOLCHAIN_DIR "${QC_ARM_TOOLCHAIN_DIR}" CACHE PATH "Directory holding arm-none-eabi-gcc (empty: PATH)")
if(QC_ARM_TOOLCHAIN_DIR)
  set(_qc_hint HINTS "${QC_ARM_TOOLCHAIN_DIR}" NO_DEFAULT_PATH)
endif()
find_program(QC_ARM_GCC arm-none-eabi-gcc ${_qc_hint} REQUIRED)
get_filename_component(_qc_bin "${QC_ARM_GCC}" DIRECTORY)

set(CMAKE_C_COMPILER   "${_qc_bin}/arm-none-eabi-gcc")
set(CMAKE_CXX_COMPILER "${_qc_bin}/arm-none-eabi-g++")
set(CMAKE_ASM_COMPILER "${_qc_bin}/arm-none-eabi-gcc")
set(CMAKE_OBJCOPY      "${_qc_bin}/arm-none-eabi-objcopy" CACHE FILEPATH "")
set(CMAKE_SIZE         "${_qc_bin}/arm-none-eabi-size" CACHE FILEPATH "")
set(CMAKE_NM           "${_qc_bin}/arm-none-eabi-nm" CACHE FILEPATH "")
set(CMAKE_OBJDUMP      "${_qc_bin}/arm-none-eabi-objdump" CACHE FILEPATH "")

#: no fused multiply-add. Cortex-M4 TRM Table 7-1 prices VFMA at 3 cycles and
# VMUL + VADD at 2, and unfused float code rounds exactly as the host build does.
# try_compile links a static library: no startup code or linker script needed.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(_qc_cpu "-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard")
set(CMAKE_C_FLAGS_INIT   "${_qc_cpu} -ffunction-sections -fdata-sections -fcallgraph-info=su")
set(CMAKE_CXX_FLAGS_INIT "${_qc_cpu} -ffunction-sections -fdata-sections -fcallgraph-info=su -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit -fno-math-errno -DEIGEN_NO_DEBUG -DNDEBUG")
set(CMAKE_C_FLAGS_INIT "${CMAKE_C_FLAGS_INIT} -DNDEBUG")
set(CMAKE_ASM_FLAGS_INIT "${_qc_cpu} -x assembler-with-cpp")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${_qc_cpu} --specs=nano.specs --specs=nosys.specs -Wl,--gc-sections")
# Eigen's asserts would pull newlib's __assert_func -> fiprintf -> stdio -> malloc.


set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE NEVER)  # Eigen3Config.cmake is a host-side header-only package

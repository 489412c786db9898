cmake_minimum_required(VERSION 3.25)
project(nftsmc_quadrotor LANGUAGES CXX C)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(ProjectWarnings)
include(Sanitizers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# No fused multiply-add, on every build: Cortex-M4 TRM Table 7-1 prices VFMA at 3 cycles and
# VMUL + VADD at 2, and unfused float code rounds the same on the host and the target.
add_compile_options(-ffp-contract=off)

add_subdirectory(firmware)
add_subdirectory(hal)

if(NOT CMAKE_CROSSCOMPILING)
  add_subdirectory(sim_host)
  include(CTest)
  if(BUILD_TESTING)
    add_subdirectory(tests)
  endif()
endif()

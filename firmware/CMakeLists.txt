# qc_core: the pure control laws (header templates + explicit instantiation for float/double).
add_library(qc_core STATIC core/src/instantiate.cpp)
target_include_directories(qc_core PUBLIC core/include)
target_link_libraries(qc_core PUBLIC Eigen3::Eigen)
# No heap in the core: Eigen asserts on any dynamic allocation.
target_compile_definitions(qc_core PUBLIC EIGEN_NO_MALLOC EIGEN_DONT_VECTORIZE)
qc_set_warnings(qc_core)

# qc_app: the control task (ISR body) on top of the HAL interface.
add_library(qc_app STATIC app/src/control_task.cpp)
target_include_directories(qc_app PUBLIC app/include)
target_link_libraries(qc_app PUBLIC qc_core qc_hal_api)
qc_set_warnings(qc_app)

if(CMAKE_CROSSCOMPILING)
  # The STM32F405 flight image and its processor-in-the-loop variant.
  add_subdirectory(board/stm32f405)
endif()

add_library(qc_hal_api INTERFACE)
target_include_directories(qc_hal_api INTERFACE include)

if(NOT CMAKE_CROSSCOMPILING)
  add_library(qc_hal_host STATIC host/src/host_hal.cpp)
  target_include_directories(qc_hal_host PUBLIC host/include)
  target_link_libraries(qc_hal_host PUBLIC qc_hal_api qc_plant)
  qc_set_warnings(qc_hal_host)
endif()

if(CMAKE_CROSSCOMPILING)
  # Pure link-protocol code (pose/telemetry frames, CRC, DShot encoding, arming): also
  # compiled on the host by tests/pil.
  add_library(qc_hal_stm32f4_proto STATIC stm32f4/src/pose_frame.cpp)
  target_include_directories(qc_hal_stm32f4_proto PUBLIC stm32f4/include)
  target_link_libraries(qc_hal_stm32f4_proto PUBLIC qc_hal_api)
  qc_set_warnings(qc_hal_stm32f4_proto)

  # Register-level board drivers and qc::hal::Hal on the STM32F405 (hal/stm32f4/**).
  add_library(qc_hal_stm32f4 STATIC stm32f4/src/clock.cpp stm32f4/src/fault.cpp
              stm32f4/src/drivers.cpp stm32f4/src/board_hal.cpp)
  target_link_libraries(qc_hal_stm32f4 PUBLIC qc_hal_stm32f4_proto)
  qc_set_warnings(qc_hal_stm32f4)
endif()

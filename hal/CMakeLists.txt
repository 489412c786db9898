add_library(qc_hal_api INTERFACE)
target_include_directories(qc_hal_api INTERFACE include)

if(NOT CMAKE_CROSSCOMPILING)
  add_library(qc_hal_host STATIC host/src/host_hal.cpp)
  target_include_directories(qc_hal_host PUBLIC host/include)
  target_link_libraries(qc_hal_host PUBLIC qc_hal_api qc_plant)
  qc_set_warnings(qc_hal_host)
endif()

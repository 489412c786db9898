# The plant (no controller code) and the SIL program.
add_library(qc_plant STATIC src/plant.cpp src/scenario.cpp src/fault.cpp)
target_include_directories(qc_plant PUBLIC include)
target_link_libraries(qc_plant PUBLIC qc_core)
qc_set_warnings(qc_plant)

add_library(qc_sil STATIC src/sil.cpp src/output.cpp)
target_include_directories(qc_sil PUBLIC include)
target_link_libraries(qc_sil PUBLIC qc_plant qc_hal_host qc_app)
qc_set_warnings(qc_sil)

add_executable(sim_host src/main.cpp)
target_link_libraries(sim_host PRIVATE qc_sil)
qc_set_warnings(sim_host)

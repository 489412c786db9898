# SIL regression: the firmware's ControlTask flying the plant through the host HAL.
qc_add_gtest(test_sil test_sil_regression.cpp test_fault_injection.cpp test_plant.cpp)

# The fast kernels (QC_FAST_MATH=1, sim_host) against libm (sim_host_libm) on the same flight.
# Tolerance: 1 mm and 1 mrad over 20 s of scenario 2. Measured: 1e-5 m (the CSV resolution at
# z = 60 m) and 1.1e-6 rad; the figures print in the test log.
add_executable(compare_runs compare_runs.cpp)
qc_set_warnings(compare_runs)
add_test(NAME sil.fast_math_matches_libm
         COMMAND ${CMAKE_COMMAND} -DFAST=$<TARGET_FILE:sim_host> -DLIBM=$<TARGET_FILE:sim_host_libm>
                 -DCMP=$<TARGET_FILE:compare_runs> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/fast_vs_libm
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/fast_vs_libm.cmake)

# SIL regression: the firmware's ControlTask flying the plant through the host HAL.
qc_add_gtest(test_sil test_sil_regression.cpp test_fault_injection.cpp)

# Baselines (SMC, IBS-SMC) and the controller switch: unit tests of each law, and SIL regression
# tests of every controller in scenarios 1-3 (both parameter sets).
qc_add_gtest(qc_baselines_unit_tests test_smc.cpp test_ibs_smc.cpp test_controller_kind.cpp)
qc_add_gtest(qc_baselines_sil_tests test_sil_baselines.cpp)

# Unit and property tests, one file per law.
qc_add_gtest(test_core
  test_ndo.cpp test_reaching_law.cpp test_attitude_nftsmc.cpp test_position_nftsmc.cpp
  test_thrust_extraction.cpp test_mixer.cpp test_command_filter.cpp test_estimator.cpp
  test_properties.cpp test_control_task.cpp test_fast_math.cpp test_attitude_filter.cpp
  test_math_helpers.cpp test_params.cpp)
qc_add_gtest(test_no_heap test_no_heap.cpp)
target_link_options(test_no_heap PRIVATE -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc)
target_compile_options(test_no_heap PRIVATE -Wno-mismatched-new-delete)  # operator new is replaced on purpose

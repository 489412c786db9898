find_package(GTest REQUIRED)
include(GoogleTest)

# qc_add_gtest(NAME src...): one gtest executable, its cases registered with ctest.
function(qc_add_gtest name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE qc_sil GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  qc_set_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

# Unit and property tests, one file per law.
qc_add_gtest(test_core
  unit/test_ndo.cpp unit/test_reaching_law.cpp unit/test_attitude_nftsmc.cpp
  unit/test_position_nftsmc.cpp unit/test_thrust_extraction.cpp unit/test_mixer.cpp
  unit/test_command_filter.cpp unit/test_estimator.cpp unit/test_properties.cpp)
qc_add_gtest(test_no_heap unit/test_no_heap.cpp)
qc_add_gtest(test_sil sil/test_sil_regression.cpp)

# Further suites live in their own folders (baselines, pil, fuzz, ...), each with a CMakeLists.txt.
foreach(sub baselines pil fuzz cli)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()

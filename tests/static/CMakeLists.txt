# Static analysis of firmware/ and hal/ as tests: clang-tidy (config: /.clang-tidy, warnings are
# errors) over the host translation units, and cppcheck over the folders. Host preset only.
if(QC_SANITIZE)
  return()
endif()
find_program(QC_CLANG_TIDY NAMES clang-tidy-14 clang-tidy)
find_program(QC_CPPCHECK cppcheck)
set(src ${PROJECT_SOURCE_DIR})
if(QC_CLANG_TIDY)
  add_test(NAME static.clang_tidy
           COMMAND ${QC_CLANG_TIDY} -p ${PROJECT_BINARY_DIR} --quiet
                   ${src}/firmware/app/src/control_task.cpp ${src}/firmware/core/src/instantiate.cpp
                   ${src}/hal/host/src/host_hal.cpp)
  set_tests_properties(static.clang_tidy PROPERTIES TIMEOUT 600)
endif()
if(QC_CPPCHECK)
  add_test(NAME static.cppcheck
           COMMAND ${QC_CPPCHECK} --enable=warning,performance,portability --std=c++17 --error-exitcode=1
                   --inline-suppr --suppress=missingIncludeSystem -q
                   -I${src}/firmware/core/include -I${src}/firmware/app/include -I${src}/hal/include
                   -I${src}/hal/host/include -I${src}/sim_host/include ${src}/firmware ${src}/hal)
endif()

# libFuzzer + ASan + UBSan build of the control task, compiled with clang (the main build may be
# gcc), and a bounded run over the committed seed corpus in ctest.
if(QC_SANITIZE)
  return()  # the harness is itself ASan+UBSan; build and run it once, in the host preset
endif()
find_program(QC_CLANGXX NAMES clang++-14 clang++)
set(QC_FUZZ_RUNS 20000 CACHE STRING "libFuzzer executions in the ctest run")
if(NOT QC_CLANGXX)
  message(WARNING "clang++ not found: fuzz test not built (tools/setup_debian.sh installs it)")
  return()
endif()
get_target_property(eigen_inc Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
set(src ${PROJECT_SOURCE_DIR})
set(fuzz_bin ${CMAKE_CURRENT_BINARY_DIR}/fuzz_control_step)
add_custom_command(
  OUTPUT ${fuzz_bin}
  COMMAND ${QC_CLANGXX} -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
          -DEIGEN_NO_MALLOC -DEIGEN_DONT_VECTORIZE -Wall -Wextra
          -I${src}/firmware/core/include -I${src}/firmware/app/include -I${src}/hal/include -I${eigen_inc}
          ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_control_step.cpp ${src}/firmware/app/src/control_task.cpp
          ${src}/firmware/core/src/instantiate.cpp -o ${fuzz_bin}
  DEPENDS fuzz_control_step.cpp ${src}/firmware/app/src/control_task.cpp
  IMPLICIT_DEPENDS CXX ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_control_step.cpp
  COMMENT "Building libFuzzer harness with clang")
add_custom_target(fuzz_control_step ALL DEPENDS ${fuzz_bin})
# New inputs go to the first (build-tree) corpus directory; the committed seeds are only read.
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/corpus_new)
add_test(NAME fuzz.control_step
         COMMAND ${fuzz_bin} -runs=${QC_FUZZ_RUNS} -seed=1 -max_len=4096 -print_final_stats=1
                 ${CMAKE_CURRENT_BINARY_DIR}/corpus_new ${CMAKE_CURRENT_SOURCE_DIR}/corpus)

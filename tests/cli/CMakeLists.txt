# The sim_host program: exit codes and outputs (tests/cli/run_cli.cmake runs one case).
function(qc_cli_test name expect_rc)
  add_test(NAME cli.${name}
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:sim_host> -DEXPECT_RC=${expect_rc}
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/${name} "-DARGS=${ARGN}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_cli.cmake)
endfunction()

qc_cli_test(flight_run 0 --scenario 2 --params flight --duration 6)
qc_cli_test(paper_run 0 --scenario 3 --params paper --duration 3)
qc_cli_test(bad_scenario 2 --scenario 7)
qc_cli_test(bad_params 2 --params fast)
qc_cli_test(bad_number 2 --duration abc)
qc_cli_test(bad_rates 2 --rate-inner 1000 --rate-outer 300)
qc_cli_test(unknown_flag 2 --wind 5)
qc_cli_test(missing_value 2 --scenario)
qc_cli_test(diverging_run 3 --scenario 2 --params paper --rate-inner 1000 --rate-outer 1000)

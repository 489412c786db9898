# ctest driver: run the cycle model on one bench ELF, then the budget and baseline checks.
# The figures and the check lines print in the test log (ctest -V or on failure).
if(NOT EXISTS ${ELF})
  message(FATAL_ERROR "bench image ${ELF} missing (build the host tree first)")
endif()
execute_process(COMMAND ${PY} ${TOOL} --elf ${ELF} --name ${VARIANT} --quick --json ${OUT}
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "m4_cycles.py failed (${rc})")
endif()
execute_process(COMMAND ${PY} ${CHECK} --measured ${OUT} --variant ${VARIANT} --budget ${BUDGET}
                --baseline ${BASELINE} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cycle gate failed: over budget or > 5 % above the baseline")
endif()

# ctest driver for the processor-in-the-loop check (cmake -P):
#  1. boot the PIL image in QEMU (netduinoplus2 = STM32F405), capture its semihosting output;
#  2. run the host SIL with the same configuration (scenario 2, flight params, float core,
#     rotors, 1 kHz / 250 Hz, 3 s, logged every 10 ms);
#  3. compare the trajectories (pil_compare).
# Inputs: QEMU ELF SIM_HOST COMPARE WORK POS_TOL ATT_TOL QEMU_TIMEOUT
file(MAKE_DIRECTORY ${WORK})
set(qemu_cmd ${QEMU} -M netduinoplus2 -nographic -semihosting-config enable=on,target=native
    -icount shift=0,sleep=off -kernel ${ELF})
string(REPLACE ";" " " shown "${qemu_cmd}")
message(STATUS "PIL: ${shown}")
execute_process(COMMAND ${qemu_cmd}
  OUTPUT_VARIABLE out ERROR_VARIABLE out  # semihosting console goes to stderr; keep both
  RESULT_VARIABLE rc TIMEOUT ${QEMU_TIMEOUT})
file(WRITE ${WORK}/pil.log "${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "PIL: qemu exited with '${rc}' (log: ${WORK}/pil.log)")
endif()
string(REGEX MATCH "PIL_BOOT[^\n]*" boot "${out}")
string(REGEX MATCH "PIL_DONE[^\n]*" done "${out}")
message(STATUS "${boot}")
message(STATUS "${done}")

execute_process(COMMAND ${SIM_HOST} --scenario 2 --params flight --actuators rotors --scalar float
  --rate-inner 1000 --rate-outer 250 --duration 3 --log-rate 100 --out ${WORK}/sil
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "PIL: sim_host failed (${rc})")
endif()

execute_process(COMMAND ${COMPARE} ${WORK}/sil/timeseries.csv ${WORK}/pil.log ${POS_TOL} ${ATT_TOL} 300
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "PIL: trajectories differ beyond tolerance (see above)")
endif()

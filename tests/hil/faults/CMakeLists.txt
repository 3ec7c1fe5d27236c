# SPDX-License-Identifier: Apache-2.0
# Safety faults of the joint module with the real processes (mrm-sim,
# mrm-joint) on vcan0 through tools/with-vcan (inside user-mode Linux on a
# kernel without CAN), label hil; each case asserts states, frames (candump)
# and times. In process: tests/firmware/module.
mrm_require_python("tests/hil/faults")
mrm_require_with_vcan("tests/hil/faults")

# The processes on vcan0. Each case boots UML once where the kernel has no CAN.
set(_faults_cases
  sim_stop_lockstep
  sim_stop_realtime
  joint_kill_restart
  inject_crc_2
  inject_crc_3
  inject_stale_2
  inject_stale_3
)
foreach(_case IN LISTS _faults_cases)
  add_test(NAME faults.vcan.${_case}
           COMMAND ${PROJECT_SOURCE_DIR}/tools/with-vcan --timeout 280 --
                   ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/hil_faults.py
                   --build ${PROJECT_BINARY_DIR} --case ${_case})
  set_tests_properties(faults.vcan.${_case} PROPERTIES LABELS hil TIMEOUT 300)
endforeach()

# The fault matrix's assertable claims: one run (a fixture: it
# boots UML itself), then 1 % loss / sustained sensor loss / recovery / the
# clean run's noise, and apart the 2x tracking claim at 1 % loss.
set(_fm ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/fault_matrix_check.py
    --build ${PROJECT_BINARY_DIR} --out ${PROJECT_BINARY_DIR}/faults_matrix)
add_test(NAME faults.matrix.run COMMAND ${_fm} --step run)
add_test(NAME faults.matrix.claims COMMAND ${_fm} --step claims)
add_test(NAME faults.matrix.tracking_1pct COMMAND ${_fm} --step tracking)
set_tests_properties(faults.matrix.run PROPERTIES LABELS hil TIMEOUT 1600
                     FIXTURES_SETUP faults_matrix)
set_tests_properties(faults.matrix.claims PROPERTIES LABELS hil TIMEOUT 60
                     FIXTURES_REQUIRED faults_matrix)
# Asserts the 2x tracking claim at 1 % loss: met since the law coasts over
# the samples it never saw (docs/frame-loss.md; joint 1 was 2.5-2.7x before).
set_tests_properties(faults.matrix.tracking_1pct PROPERTIES LABELS hil TIMEOUT 60
                     FIXTURES_REQUIRED faults_matrix)

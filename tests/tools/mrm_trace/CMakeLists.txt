# SPDX-License-Identifier: Apache-2.0
# Tests of mrm-trace on the golden traces in tests/data (regenerate with
# tests/data/regenerate.sh) and on vcan (label hil, through tools/with-vcan).
set(_trace $<TARGET_FILE:mrm-trace>)
set(_data ${PROJECT_SOURCE_DIR}/tests/data)
foreach(_sit delighting sadness fusion)
  add_test(NAME trace.golden.${_sit}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/golden_test.sh ${_trace} ${_data} ${_sit})
  set_tests_properties(trace.golden.${_sit} PROPERTIES TIMEOUT 60)
endforeach()
add_test(NAME trace.malformed
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/malformed_test.sh ${_trace} ${_data})
add_test(NAME trace.resim_driver
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/resim_driver_test.sh ${_trace} ${PROJECT_SOURCE_DIR})
set_tests_properties(trace.resim_driver PROPERTIES TIMEOUT 60)
add_test(NAME trace.busload
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/busload_test.sh ${_trace} ${_data})
mrm_require_with_vcan("trace.record_readers, trace.joint_replay")
add_test(NAME trace.record_readers
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/record_test.sh ${PROJECT_SOURCE_DIR}/tools/with-vcan
                 ${_trace} ${_data})
add_test(NAME trace.joint_replay
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/joint_replay_test.sh ${PROJECT_SOURCE_DIR}/tools/with-vcan
                 ${_trace} $<TARGET_FILE:mrm-joint> ${_data})
set_tests_properties(trace.record_readers trace.joint_replay PROPERTIES
  LABELS hil TIMEOUT 180 SKIP_RETURN_CODE 77)
add_test(NAME trace.fd_trace
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fd_trace_test.sh ${_trace} ${PROJECT_SOURCE_DIR})
set_tests_properties(trace.fd_trace PROPERTIES TIMEOUT 120)
# Bad input: every row of bad_input.txt exits with its status and names the
# flag, the value and the reason (tests/support/bad_input_table.sh).
add_test(NAME trace.bad_input
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/support/bad_input_table.sh ${_trace}
                 ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.txt ${PROJECT_SOURCE_DIR})
set_tests_properties(trace.bad_input PROPERTIES TIMEOUT 300)
add_test(NAME trace.export_bad_input
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/export_bad_input_test.sh ${_trace} ${PROJECT_SOURCE_DIR})

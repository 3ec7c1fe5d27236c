# SPDX-License-Identifier: Apache-2.0
# Tests of tools/with-vcan: runs a command where vcan0 is up, natively or inside
# User-mode Linux (see tools/with-vcan.md). Label "hil"; each case boots UML once
# (about 2-3 s) on a kernel without CAN.
mrm_require_with_vcan("tests/with_vcan")
set(_with_vcan ${CMAKE_SOURCE_DIR}/tools/with-vcan)
set(_with_vcan_test ${CMAKE_CURRENT_SOURCE_DIR}/test_with_vcan.sh)
set(_with_vcan_cases
  exit_status
  stdout_stderr
  args_with_spaces
  env_and_cwd
  ip_link
  cansend_candump
  missing_command
  missing_uml
  uml_boot_failure
  timeout
  concurrent_uml
  vcan_echo_netem
)
foreach(_case IN LISTS _with_vcan_cases)
  add_test(NAME with_vcan.${_case}
           COMMAND bash ${_with_vcan_test} ${_with_vcan} ${_case})
  set_tests_properties(with_vcan.${_case} PROPERTIES
    LABELS hil
    TIMEOUT 90
    SKIP_RETURN_CODE 77)
endforeach()

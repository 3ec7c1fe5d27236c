# SPDX-License-Identifier: Apache-2.0
# mrm-master on bad input: every row of bad_input.txt exits with its status and
# names the flag, the value and the reason (tests/support/bad_input_table.sh).
add_test(NAME master.bad_input
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/support/bad_input_table.sh $<TARGET_FILE:mrm-master>
                 ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.txt ${PROJECT_SOURCE_DIR})
set_tests_properties(master.bad_input PROPERTIES TIMEOUT 300)

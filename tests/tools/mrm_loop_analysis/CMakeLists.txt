# SPDX-License-Identifier: Apache-2.0
# mrm-loop-analysis on bad input and on gains the loader refuses.
add_test(NAME loop_analysis.cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:mrm-loop-analysis>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(loop_analysis.cli PROPERTIES TIMEOUT 120)
# Bad input: every row of bad_input.txt exits with its status and names the
# flag, the value and the reason (tests/support/bad_input_table.sh).
add_test(NAME loop_analysis.bad_input
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/support/bad_input_table.sh $<TARGET_FILE:mrm-loop-analysis>
                 ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.txt ${PROJECT_SOURCE_DIR})
set_tests_properties(loop_analysis.bad_input PROPERTIES TIMEOUT 120)

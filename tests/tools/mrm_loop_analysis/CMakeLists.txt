# SPDX-License-Identifier: Apache-2.0
# mrm-loop-analysis on bad input and on gains the loader refuses.
add_test(NAME loop_analysis.cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:mrm-loop-analysis>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(loop_analysis.cli PROPERTIES TIMEOUT 120)
# Bad input: bad_input.txt (tests/support/CMakeLists.txt).
mrm_bad_input_test(loop_analysis mrm-loop-analysis)

# SPDX-License-Identifier: Apache-2.0
# config/mrm.dbc and PROTOCOL.md's tables are generated from the wire table
# (tools/mrm_wire_gen); the check fails when a committed file differs.
add_test(NAME protocol.wire_generated
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/wire_generated_test.sh $<TARGET_FILE:mrm-wire-gen>
                 ${PROJECT_SOURCE_DIR})
# Bad input: every row of bad_input.txt exits with its status and names the
# flag, the value and the reason (tests/support/bad_input_table.sh).
add_test(NAME wire_gen.bad_input
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/support/bad_input_table.sh $<TARGET_FILE:mrm-wire-gen>
                 ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.txt ${PROJECT_SOURCE_DIR})
set_tests_properties(wire_gen.bad_input PROPERTIES TIMEOUT 120)

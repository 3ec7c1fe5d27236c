# SPDX-License-Identifier: Apache-2.0
# config/mrm.dbc and PROTOCOL.md's tables are generated from the wire table
# (tools/mrm_wire_gen); the check fails when a committed file differs.
add_test(NAME protocol.wire_generated
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/wire_generated_test.sh $<TARGET_FILE:mrm-wire-gen>
                 ${PROJECT_SOURCE_DIR})
# Bad input: bad_input.txt (tests/support/CMakeLists.txt).
mrm_bad_input_test(wire_gen mrm-wire-gen)

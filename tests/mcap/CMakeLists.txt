# SPDX-License-Identifier: Apache-2.0
# The MCAP writer (mcap/), through `mrm-trace export --mcap`, read back by the
# format's reference reader @mcap/core (node, tests/npm, installed by
# tools/setup-deps.sh).
add_test(NAME mcap.reference_reader
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/reference_reader_test.sh $<TARGET_FILE:mrm-trace>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(mcap.reference_reader PROPERTIES TIMEOUT 180)
add_test(NAME mcap.foxglove_layout
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layout_test.sh $<TARGET_FILE:mrm-trace>
                 ${PROJECT_SOURCE_DIR})

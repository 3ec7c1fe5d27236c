# SPDX-License-Identifier: Apache-2.0
# mrm-peer-bench (tools/mrm_peer_bench): its table on the 2-joint bench, and
# bad input: bad_input.txt (tests/support/CMakeLists.txt).
add_test(NAME peer_bench.table
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/table_test.sh $<TARGET_FILE:mrm-peer-bench>
                 ${PROJECT_SOURCE_DIR})
mrm_bad_input_test(peer_bench mrm-peer-bench)

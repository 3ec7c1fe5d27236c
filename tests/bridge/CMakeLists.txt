# SPDX-License-Identifier: Apache-2.0
# The live bridge (bridge/) without a bus: mrm-bridge --replay, the npm
# Foxglove client and misbehaving clients (tests/npm). On vcan: hil.bridge_chain6.
add_test(NAME bridge.replay_clients
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/replay_test.sh ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR} 0.5)
set_tests_properties(bridge.replay_clients PROPERTIES TIMEOUT 180)
add_test(NAME bridge.bad_input
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bad_input_test.sh ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR})

# SPDX-License-Identifier: Apache-2.0
# mrm-bridge: the arm's buses, live, over the Foxglove WebSocket protocol.
add_executable(mrm-bridge main.cc)
target_link_libraries(mrm-bridge PRIVATE mrm_bridge mrm_arm_config CLI11::CLI11)
set_target_properties(mrm-bridge PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# SPDX-License-Identifier: Apache-2.0
add_executable(mrm-joint main.cc)
target_link_libraries(mrm-joint PRIVATE mrm_runtime mrm_hal mrm_arm_config mrm_cli)
set_target_properties(mrm-joint PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

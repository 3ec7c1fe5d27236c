# SPDX-License-Identifier: Apache-2.0
add_executable(mrm-master main.cc cmd_run.cc run_stats.cc cmd_status.cc cmd_nmt.cc open_port.cc
                          cmd_identify.cc)
target_link_libraries(mrm-master PRIVATE mrm_master mrm_hal mrm_arm_ports mrm_arm_config mrm_cli
                      mrm_candump)
set_target_properties(mrm-master PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

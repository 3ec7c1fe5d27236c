# SPDX-License-Identifier: Apache-2.0
add_executable(mrm-lab main.cc loss_sweep.cc torque_need_cmd.cc identify_cmd.cc tune_cmd.cc
                       interaction_cmd.cc)
target_link_libraries(mrm-lab PRIVATE mrm_sweep mrm_interaction_eval mrm_lab mrm_identify mrm_bench_config mrm_hal
                                      mrm_cli)
set_target_properties(mrm-lab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

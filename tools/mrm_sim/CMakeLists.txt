# SPDX-License-Identifier: Apache-2.0
add_executable(mrm-sim main.cc)
target_link_libraries(mrm-sim PRIVATE mrm_sim_bus mrm_hal mrm_arm_ports mrm_bench_config mrm_cli)
set_target_properties(mrm-sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

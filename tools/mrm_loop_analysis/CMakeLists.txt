# SPDX-License-Identifier: Apache-2.0
add_executable(mrm-loop-analysis main.cc)
target_link_libraries(mrm-loop-analysis PRIVATE mrm_loop_analysis mrm_bench_config mrm_cli)
set_target_properties(mrm-loop-analysis PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

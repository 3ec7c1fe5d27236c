# SPDX-License-Identifier: Apache-2.0
# mrm-peer-bench: the plant beside MuJoCo on the same arms (docs/speed.md).
add_executable(mrm-peer-bench main.cc)
target_link_libraries(mrm-peer-bench PRIVATE mrm_mujoco_peer mrm_bench_config mrm_sim_bus mrm_cli)
set_target_properties(mrm-peer-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

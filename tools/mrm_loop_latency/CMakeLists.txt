# SPDX-License-Identifier: Apache-2.0
# mrm-loop-latency (wrapper: tools/loop-latency): the real-time loop's wake-up
# latency next to cyclictest's (rt-tests), same run.
add_executable(mrm-loop-latency main.cc cyclictest_histogram.cc master_round.cc)
target_link_libraries(mrm-loop-latency PRIVATE mrm_master mrm_runtime mrm_hal mrm_sim_bus mrm_bench_config
                      mrm_cli Threads::Threads)
set_target_properties(mrm-loop-latency PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

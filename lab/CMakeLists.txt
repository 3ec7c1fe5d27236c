# SPDX-License-Identifier: Apache-2.0
# mrm_lab: a bench run over the bus (mrm-sim, mrm-joint and mrm-master as
# processes on vcan), its checks, and the selection of benches and situations.
add_library(mrm_lab STATIC bus_run.cc bus_run_files.cc child_process.cc bus_processes.cc
                           bus_results.cc bus_compare.cc bus_check.cc selection.cc
                           identify_run.cc)
target_include_directories(mrm_lab PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mrm_lab PUBLIC mrm_arm_config mrm_sim_bus mrm_bench_config mrm_trace mrm_master)

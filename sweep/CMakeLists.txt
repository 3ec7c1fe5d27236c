# SPDX-License-Identifier: Apache-2.0
# mrm_sweep: many benches in parallel, the summary, its picture and the
# family's acceptance criteria.
add_library(mrm_sweep STATIC sweep.cc sweep_summary.cc sweep_check.cc known_failures.cc
                             before_fault.cc listed_lines.cc member_list.cc sweep_plot.cc sweep_progress.cc)
target_include_directories(mrm_sweep PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mrm_sweep PUBLIC mrm_lab mrm_bench_config mrm_cli Threads::Threads)

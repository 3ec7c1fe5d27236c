add_library(mrm_report STATIC metrics_report.cc bus_run.cc bus_check.cc selection.cc)
target_include_directories(mrm_report PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mrm_report PUBLIC mrm_sim mrm_config mrm_trace)

# mrm-lab sweep / check: many benches in parallel, the summary, its picture and
# issue 8's acceptance criteria.
add_library(mrm_sweep STATIC sweep.cc sweep_summary.cc sweep_check.cc sweep_plot.cc
                             sweep_progress.cc)
target_link_libraries(mrm_sweep PUBLIC mrm_report mrm_config CLI11::CLI11 Threads::Threads)

add_executable(mrm-lab main.cc loss_sweep.cc)
target_link_libraries(mrm-lab PRIVATE mrm_sweep mrm_report mrm_config CLI11::CLI11)
set_target_properties(mrm-lab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

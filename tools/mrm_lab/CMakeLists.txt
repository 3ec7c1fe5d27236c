add_library(mrm_report STATIC metrics_report.cc bus_run.cc)
target_include_directories(mrm_report PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mrm_report PUBLIC mrm_sim mrm_config)

add_executable(mrm-lab main.cc)
target_link_libraries(mrm-lab PRIVATE mrm_report mrm_config CLI11::CLI11)
target_compile_definitions(mrm-lab PRIVATE MRM_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/config/bench_2joint.yaml")
set_target_properties(mrm-lab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# Micro-benchmarks of the control step and the simulated plant. Not a ctest:
#   ./build/bench_control
add_executable(bench_control bench_control.cc)
target_link_libraries(bench_control PRIVATE mrm_control mrm_module mrm_sim_bus mrm_bench_config
                                            benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(bench_control PRIVATE MRM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(bench_control PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

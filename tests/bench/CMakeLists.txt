# SPDX-License-Identifier: Apache-2.0
# Micro-benchmarks (Google Benchmark), not ctests: ./build/bench_control,
# ./build/bench_codec, ./build/bench_trace, ./build/bench_decode. What each
# measures: the top of its source.
add_executable(bench_control bench_control.cc)
target_link_libraries(bench_control PRIVATE mrm_control mrm_module mrm_sim_bus mrm_bench_config
                                            benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(bench_control PRIVATE MRM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(bench_codec bench_codec.cc)
target_link_libraries(bench_codec PRIVATE mrm_protocol benchmark::benchmark benchmark::benchmark_main)

add_executable(bench_trace bench_trace.cc)
target_link_libraries(bench_trace PRIVATE mrm_trace mrm_bench_config benchmark::benchmark)
target_compile_definitions(bench_trace PRIVATE
  MRM_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/config/bench_2joint.yaml"
  MRM_DEFAULT_DBC="${PROJECT_SOURCE_DIR}/config/mrm.dbc")

set_target_properties(bench_control bench_codec bench_trace PROPERTIES
                      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# Decode throughput against a memcpy baseline of the same frames, as a ratio.
add_executable(bench_decode bench_decode.cc)
target_link_libraries(bench_decode PRIVATE mrm_protocol benchmark::benchmark)
set_target_properties(bench_decode PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# SPDX-License-Identifier: Apache-2.0
# mrm-mcu-vectors: the golden traces as a C++ table for the Cortex-M7 replay
# image (firmware/mcu), checked on the host with the same replay code first.
add_executable(mrm-mcu-vectors main.cc write_vectors.cc)
target_include_directories(mrm-mcu-vectors PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(mrm-mcu-vectors PRIVATE mrm_trace mrm_bench_config mrm_mcu_replay mrm_cli)
target_compile_definitions(mrm-mcu-vectors PRIVATE
  MRM_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/config/bench_2joint.yaml")
set_target_properties(mrm-mcu-vectors PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# SPDX-License-Identifier: Apache-2.0
# mrm-trace: record / replay / decode / analyze / resim / busload of candump logs.
add_executable(mrm-trace main.cc cmd_decode.cc cmd_bench.cc cmd_can.cc cmd_busload.cc
                         cmd_export.cc cmd_inject.cc cmd_identify.cc)
target_link_libraries(mrm-trace PRIVATE mrm_trace mrm_identify mrm_bench_config mrm_hal mrm_cli)
set_target_properties(mrm-trace PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# mrm-trace: record / replay / decode / analyze / resim / busload of candump logs.
add_library(mrm_trace STATIC analyze.cc busload.cc frame_decoder.cc inject_plan.cc resim.cc synth.cc
                             trace_input.cc)
target_include_directories(mrm_trace PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mrm_trace PUBLIC mrm_candump mrm_dbc mrm_sim mrm_module mrm_protocol)

add_executable(mrm-trace main.cc cmd_decode.cc cmd_bench.cc cmd_can.cc cmd_busload.cc
                         cmd_inject.cc)
target_link_libraries(mrm-trace PRIVATE mrm_trace mrm_config mrm_hal CLI11::CLI11)
set_target_properties(mrm-trace PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

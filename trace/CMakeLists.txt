# SPDX-License-Identifier: Apache-2.0
# mrm_trace: decode, analyse, plan the bus load of, inject into and
# re-simulate candump traces; tools/mrm_trace is the program.
add_library(mrm_trace STATIC analyze.cc busload.cc frame_decoder.cc inject_plan.cc mcap_export.cc
                             resim.cc shadow_joints.cc synth.cc trace_input.cc wire_json.cc)
target_include_directories(mrm_trace PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mrm_trace PUBLIC mrm_candump mrm_dbc mrm_sim_bus mrm_module mrm_protocol
                                PRIVATE mrm_mcap)

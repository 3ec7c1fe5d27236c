# SPDX-License-Identifier: Apache-2.0
# mrm-can-latency: the CAN latency benchmark behind tools/can-latency (which
# runs it through tools/with-vcan). Not a ctest: timings are machine-dependent.
add_executable(mrm-can-latency main.cc raw_can.cc)
target_include_directories(mrm-can-latency PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(mrm-can-latency PRIVATE mrm_protocol mrm_cli)
set_target_properties(mrm-can-latency PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# It starts mrm-joint from its own folder.
add_dependencies(mrm-can-latency mrm-joint)

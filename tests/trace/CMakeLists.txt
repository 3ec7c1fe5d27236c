# Tests of mrm-trace on the golden traces in tests/data (regenerate with
# tests/data/regenerate.sh) and on vcan (label hil, through tools/with-vcan).
set(_trace $<TARGET_FILE:mrm-trace>)
set(_data ${PROJECT_SOURCE_DIR}/tests/data)
foreach(_sit delighting sadness fusion)
  add_test(NAME trace.golden.${_sit}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/golden_test.sh ${_trace} ${_data} ${_sit})
  set_tests_properties(trace.golden.${_sit} PROPERTIES TIMEOUT 60)
endforeach()
add_test(NAME trace.malformed
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/malformed_test.sh ${_trace} ${_data})
add_test(NAME trace.resim_driver
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/resim_driver_test.sh ${_trace} ${PROJECT_SOURCE_DIR})
set_tests_properties(trace.resim_driver PROPERTIES TIMEOUT 60)
add_test(NAME trace.busload
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/busload_test.sh ${_trace} ${_data})
add_test(NAME trace.record_readers
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/record_test.sh ${PROJECT_SOURCE_DIR}/tools/with-vcan
                 ${_trace} ${_data})
add_test(NAME trace.joint_replay
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/joint_replay_test.sh ${PROJECT_SOURCE_DIR}/tools/with-vcan
                 ${_trace} $<TARGET_FILE:mrm-joint> ${_data})
set_tests_properties(trace.record_readers trace.joint_replay PROPERTIES
  LABELS hil TIMEOUT 180 SKIP_RETURN_CODE 77)

# Parse + decode and analyze rates (>= 1 M frames/s wanted). Not a ctest:
#   ./build/bench_trace
add_executable(bench_trace bench_trace.cc)
target_link_libraries(bench_trace PRIVATE mrm_trace mrm_bench_config benchmark::benchmark)
target_compile_definitions(bench_trace PRIVATE
  MRM_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/config/bench_2joint.yaml"
  MRM_DEFAULT_DBC="${PROJECT_SOURCE_DIR}/config/mrm.dbc")
set_target_properties(bench_trace PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# mrm-trace inject's plan parser.
add_executable(inject_plan_tests inject_plan_test.cc)
target_link_libraries(inject_plan_tests PRIVATE mrm_trace GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(inject_plan_tests TEST_PREFIX "trace." DISCOVERY_TIMEOUT 30)

# The bus planning of `mrm-trace busload --config` (trace/busload.h).
add_executable(busload_plan_test busload_plan_test.cc)
target_link_libraries(busload_plan_test PRIVATE mrm_trace mrm_bench_config GTest::gtest_main)
target_compile_definitions(busload_plan_test PRIVATE MRM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(busload_plan_test TEST_PREFIX "trace." DISCOVERY_TIMEOUT 30)
add_test(NAME trace.fd_trace
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fd_trace_test.sh ${_trace} ${PROJECT_SOURCE_DIR})
set_tests_properties(trace.fd_trace PROPERTIES TIMEOUT 120)

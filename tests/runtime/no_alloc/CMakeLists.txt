# SPDX-License-Identifier: Apache-2.0
# mrm-joint's real-time loop allocates nothing, takes no mutex and writes
# nothing from its thread (mrm_rt_test: tests/support). A real 1 kHz loop: run
# alone, not beside other tests competing for the two cores (its
# fault-sequence checks assume the loop keeps time).
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=thread")
  # The tsan preset: the same running loop and its threads (the simulator,
  # the telemetry logger, the snapshot reporter) under ThreadSanitizer,
  # without the interposer (it replaces malloc, which TSan must own).
  add_executable(rt_loop_tsan_test loop_no_alloc_test.cc)
  target_link_libraries(rt_loop_tsan_test PRIVATE mrm_runtime mrm_hal mrm_sim_bus mrm_bench_config
                        GTest::gtest_main)
  target_compile_definitions(rt_loop_tsan_test PRIVATE MRM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                       MRM_WITHOUT_INTERPOSER)
  set_target_properties(rt_loop_tsan_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  include(GoogleTest)
  gtest_discover_tests(rt_loop_tsan_test TEST_PREFIX "rt_tsan." DISCOVERY_TIMEOUT 30
                       PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE)
else()
  mrm_rt_test(rt_loop_no_alloc_test loop_no_alloc_test.cc PROPERTIES TIMEOUT 60 RUN_SERIAL TRUE)
endif()

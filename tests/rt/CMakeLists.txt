# Real-time properties of mrm-joint's loop. Own binary: it links the
# allocation interposer (tests/support: allocator, operator new/delete and
# pthread_mutex_lock, counted per thread).
include(GoogleTest)

add_executable(rt_loop_no_alloc_test test_loop_no_alloc.cc)
target_link_libraries(rt_loop_no_alloc_test PRIVATE mrm_runtime mrm_hal mrm_sim mrm_config
                      mrm_test_alloc_interposer GTest::gtest_main)
target_compile_definitions(rt_loop_no_alloc_test PRIVATE MRM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(rt_loop_no_alloc_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
gtest_discover_tests(rt_loop_no_alloc_test TEST_PREFIX "rt." DISCOVERY_TIMEOUT 30
                     # A real 1 kHz loop: run alone, not beside other tests competing for
                     # the two cores (its fault-sequence checks assume the loop keeps time).
                     PROPERTIES TIMEOUT 60 RUN_SERIAL TRUE)

# The simulated modules' cycle loop (mrm-sim --modules-only) allocates nothing
# once its run is set up: its answer to SYNC is timed by the joints' deadline.
add_executable(rt_sim_modules_no_alloc_test test_sim_modules_no_alloc.cc)
target_link_libraries(rt_sim_modules_no_alloc_test PRIVATE mrm_runtime mrm_hal mrm_sim mrm_config
                      mrm_test_alloc_interposer GTest::gtest_main)
target_compile_definitions(rt_sim_modules_no_alloc_test PRIVATE MRM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(rt_sim_modules_no_alloc_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
gtest_discover_tests(rt_sim_modules_no_alloc_test TEST_PREFIX "rt." DISCOVERY_TIMEOUT 30
                     PROPERTIES TIMEOUT 120)

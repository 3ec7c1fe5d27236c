# Real-time properties: the code on a hard-real-time path allocates nothing,
# takes no mutex and writes nothing from its thread. Each test is its own
# binary: it links the allocation interposer (tests/support: allocator,
# operator new/delete and pthread_mutex_lock, counted per thread).
include(GoogleTest)

function(mrm_rt_test target source)
  add_executable(${target} ${source})
  target_link_libraries(${target} PRIVATE mrm_runtime mrm_hal mrm_sim_bus mrm_bench_config
                        mrm_test_alloc_interposer GTest::gtest_main)
  target_compile_definitions(${target} PRIVATE MRM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  gtest_discover_tests(${target} TEST_PREFIX "rt." DISCOVERY_TIMEOUT 30 ${ARGN})
endfunction()

# mrm-joint's real-time loop. A real 1 kHz loop: run alone, not beside other
# tests competing for the two cores (its fault-sequence checks assume the loop
# keeps time).
mrm_rt_test(rt_loop_no_alloc_test test_loop_no_alloc.cc PROPERTIES TIMEOUT 60 RUN_SERIAL TRUE)
# The simulated modules' cycle loop (mrm-sim --modules-only), once its run is
# set up: its answer to SYNC is timed by the joints' sensor deadline.
mrm_rt_test(rt_sim_modules_no_alloc_test test_sim_modules_no_alloc.cc PROPERTIES TIMEOUT 120)
# mrm-master's SYNC loops, both clocks: a real 1 ms loop in the real-time runs.
mrm_rt_test(rt_master_loops_no_alloc_test test_master_loops_no_alloc.cc PROPERTIES TIMEOUT 60)
target_link_libraries(rt_master_loops_no_alloc_test PRIVATE mrm_master)

# Real-time properties of mrm-joint's loop. Own binary: it interposes the
# allocator, operator new/delete and pthread_mutex_lock, counting per thread.
include(GoogleTest)

add_executable(rt_loop_no_alloc_test test_loop_no_alloc.cc)
target_link_libraries(rt_loop_no_alloc_test PRIVATE mrm_joint_runtime mrm_hal mrm_sim mrm_config
                      GTest::gtest_main ${CMAKE_DL_LIBS})
target_compile_definitions(rt_loop_no_alloc_test PRIVATE MRM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The interposer must not be optimised away, nor new/delete pairs elided.
target_compile_options(rt_loop_no_alloc_test PRIVATE -fno-builtin)
set_target_properties(rt_loop_no_alloc_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
gtest_discover_tests(rt_loop_no_alloc_test TEST_PREFIX "rt." DISCOVERY_TIMEOUT 30
                     PROPERTIES TIMEOUT 60)

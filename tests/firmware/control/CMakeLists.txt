# SPDX-License-Identifier: Apache-2.0
# Unit tests of the per-joint control law (firmware/control), each term against
# hand-computed values, and a no-allocation proof of the control step.
include(GoogleTest)

add_executable(control_tests
  math_test.cc
  tsm_test.cc
  friction_test.cc
  friction_scale_test.cc
  eso_filter_test.cc
  trajectory_test.cc
  controller_test.cc
  param_table_test.cc
  elementary_test.cc
  param_check_test.cc
  elastic_sensing_test.cc
)
target_link_libraries(control_tests PRIVATE mrm_control mrm_sim_bus GTest::gtest_main)
set_target_properties(control_tests PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
gtest_discover_tests(control_tests TEST_PREFIX "control." DISCOVERY_TIMEOUT 30)

# Own binary: it links the allocation interposer (tests/support), counting
# only inside explicitly armed regions.
add_executable(control_no_alloc_test no_alloc_test.cc)
target_link_libraries(control_no_alloc_test PRIVATE mrm_control mrm_test_alloc_interposer
                      GTest::gtest_main)
set_target_properties(control_no_alloc_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
gtest_discover_tests(control_no_alloc_test TEST_PREFIX "control." DISCOVERY_TIMEOUT 30)

# SPDX-License-Identifier: Apache-2.0
# The linearised loop (loop_analysis) against the firmware law, and the
# shipped gains' stability margins over the module family.
include(GoogleTest)
add_executable(loop_analysis_tests loop_model_test.cc elastic_model_test.cc friction_drift_test.cc
               noise_gain_test.cc)
target_link_libraries(loop_analysis_tests PRIVATE mrm_loop_analysis mrm_bench_config GTest::gtest_main)
target_compile_definitions(loop_analysis_tests PRIVATE MRM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(loop_analysis_tests PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
gtest_discover_tests(loop_analysis_tests TEST_PREFIX "loop_analysis." DISCOVERY_TIMEOUT 30)

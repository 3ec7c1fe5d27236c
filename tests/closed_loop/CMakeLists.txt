# SPDX-License-Identifier: Apache-2.0
# Closed-loop, reproducibility and n-joint tests of the control core on the
# simulated bench (in-process, through the wire codec).
add_executable(closed_loop_tests closed_loop_test.cc reproducibility_test.cc chain_test.cc
                                 elastic_test.cc friction_drift_test.cc interaction_test.cc)
target_link_libraries(closed_loop_tests PRIVATE mrm_sim_bus mrm_bench_config GTest::gtest_main)
target_compile_definitions(closed_loop_tests PRIVATE MRM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
include(GoogleTest)
gtest_discover_tests(closed_loop_tests PROPERTIES TIMEOUT 600 DISCOVERY_TIMEOUT 60)

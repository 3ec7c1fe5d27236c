# SPDX-License-Identifier: Apache-2.0
# Unit tests of the joint module (firmware/module): its state machines and
# safety faults in process, against a capture port, and the counter tables
# against their consumers (ctest faults.module.*).
# The same faults on vcan0 with the real processes: tests/hil/faults.
include(GoogleTest)

add_executable(faults_module_tests joint_module_test.cc state_machines_test.cc
                                   frozen_sensor_test.cc counters_test.cc
                                   duplicate_node_test.cc identification_limits_test.cc
                                   authenticated_joint_test.cc)
target_link_libraries(faults_module_tests PRIVATE mrm_module mrm_sim_bus mrm_bench_config mrm_master
                      GTest::gtest_main)
target_compile_definitions(faults_module_tests PRIVATE MRM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(faults_module_tests PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
gtest_discover_tests(faults_module_tests TEST_PREFIX "faults.module." DISCOVERY_TIMEOUT 30)

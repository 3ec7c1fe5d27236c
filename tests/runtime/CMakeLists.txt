# SPDX-License-Identifier: Apache-2.0
# Unit tests of runtime/. Plain unit tests in every build; the `tsan` preset
# (docs/sanitizers.md) runs them under ThreadSanitizer.
include(GoogleTest)

# The lock-free hand-overs between threads, under load: the SPSC ring, the
# joint's telemetry logger and the bench's CSV writer. Under ThreadSanitizer a
# missing acquire/release shows up as a data race.
add_executable(threads_tests threads_test.cc)
target_link_libraries(threads_tests PRIVATE mrm_runtime mrm_sim_bus GTest::gtest_main)
gtest_discover_tests(threads_tests TEST_PREFIX "threads." DISCOVERY_TIMEOUT 30
                     PROPERTIES TIMEOUT 120)

# The drivers of mrm-joint (lock-step and real-time) hand the port's bus-off
# to the module (tests/support/inproc_bus), and the real-time loop's sensor
# supervision counts periods.
add_executable(faults_driver_tests drivers_bus_off_test.cc realtime_supervision_test.cc)
target_link_libraries(faults_driver_tests PRIVATE mrm_runtime mrm_hal mrm_test_inproc_bus mrm_sim_bus mrm_bench_config
                      GTest::gtest_main)
target_compile_definitions(faults_driver_tests PRIVATE MRM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(faults_driver_tests PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
gtest_discover_tests(faults_driver_tests TEST_PREFIX "faults.driver." DISCOVERY_TIMEOUT 30)

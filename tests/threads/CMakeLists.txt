# The lock-free hand-overs between threads, under load: the SPSC ring, the
# joint's telemetry logger and the bench's CSV writer. Plain unit tests in
# every build; the `tsan` preset (docs/sanitizers.md) runs them under
# ThreadSanitizer, where a missing acquire/release shows up as a data race.
include(GoogleTest)
add_executable(threads_tests threads_test.cc)
target_link_libraries(threads_tests PRIVATE mrm_runtime mrm_sim_bus GTest::gtest_main)
gtest_discover_tests(threads_tests TEST_PREFIX "threads." DISCOVERY_TIMEOUT 30
                     PROPERTIES TIMEOUT 120)

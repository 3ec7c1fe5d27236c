# Unit tests of the bench metrics (sim_bus/metrics) on synthetic signals.
add_executable(metrics_tests oscillation_test.cc)
target_link_libraries(metrics_tests PRIVATE mrm_sim_bus GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(metrics_tests PROPERTIES TIMEOUT 60 DISCOVERY_TIMEOUT 60)

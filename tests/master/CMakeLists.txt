# SPDX-License-Identifier: Apache-2.0
# The bus master's state machine (master/), no CAN: a capture port
# (tests/support) records what it sends. Its ctest names are deploy.*, beside
# the master's tests on vcan0 (tests/deploy).
if(NOT TARGET mrm_master)
  return()
endif()
include(GoogleTest)
add_executable(test_bus_master bus_master_test.cc)
target_link_libraries(test_bus_master PRIVATE mrm_master GTest::gtest_main)
gtest_discover_tests(test_bus_master TEST_PREFIX "deploy." DISCOVERY_TIMEOUT 30)
# The lock-step loop under a babbler from before its first SYNC, simulated
# bus and clock (tools/fault-matrix's babble_*_sync0 rows on vcan0).
add_executable(test_master_babbler babbler_start_test.cc)
target_link_libraries(test_master_babbler PRIVATE mrm_master GTest::gtest_main)
gtest_discover_tests(test_master_babbler TEST_PREFIX "deploy." DISCOVERY_TIMEOUT 30)

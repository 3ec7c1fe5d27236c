# SPDX-License-Identifier: Apache-2.0
# Unit tests of candump (mrm_candump): no CAN needed. Their ctest names are
# trace_io.*.
include(GoogleTest)
add_executable(candump_tests candump_test.cc)
target_link_libraries(candump_tests PRIVATE mrm_candump GTest::gtest_main)
gtest_discover_tests(candump_tests TEST_PREFIX "trace_io." DISCOVERY_TIMEOUT 30)

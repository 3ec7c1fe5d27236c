# SPDX-License-Identifier: Apache-2.0
# The argument layer (cli/), check by check.
include(GoogleTest)
add_executable(cli_tests cli_test.cc)
target_link_libraries(cli_tests PRIVATE mrm_cli GTest::gtest_main)
gtest_discover_tests(cli_tests TEST_PREFIX "cli." DISCOVERY_TIMEOUT 30)

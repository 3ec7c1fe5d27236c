# SPDX-License-Identifier: Apache-2.0
# Unit tests of the DBC parser (dbc/) on small inline databases. Their ctest
# names are protocol.* (ctest -R protocol: the wire's tests and its parser's).
include(GoogleTest)
add_executable(dbc_tests dbc_parser_test.cc)
target_link_libraries(dbc_tests PRIVATE mrm_dbc GTest::gtest_main)
gtest_discover_tests(dbc_tests TEST_PREFIX "protocol." DISCOVERY_TIMEOUT 30)

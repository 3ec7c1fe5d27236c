# SPDX-License-Identifier: Apache-2.0
# firmware/auth: AES-128-CMAC against RFC 4493, the authenticated layouts.
include(GoogleTest)
add_executable(auth_tests cmac_rfc4493_test.cc secoc_test.cc)
target_link_libraries(auth_tests PRIVATE mrm_auth GTest::gtest_main)
gtest_discover_tests(auth_tests TEST_PREFIX "auth." DISCOVERY_TIMEOUT 30)

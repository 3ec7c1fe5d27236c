# SPDX-License-Identifier: Apache-2.0
# Unit tests of arm_ports/ (multi_can_port on the in-process bus). Their cases
# are linked into test_hal and run in its ctest hal_unit (tests/hal).
add_library(arm_ports_test_cases OBJECT multi_can_port_test.cc)
target_link_libraries(arm_ports_test_cases PUBLIC mrm_arm_ports mrm_test_inproc_bus GTest::gtest)

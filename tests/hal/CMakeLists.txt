# SPDX-License-Identifier: Apache-2.0
# Unit tests of hal/: need no CAN in the kernel (the SocketCAN part checks the errno-97
# message there, or real frames where AF_CAN works).
add_executable(test_hal
  can_error_test.cc
  inproc_bus_test.cc
  monotonic_clock_test.cc
  rt_setup_test.cc
  socketcan_open_test.cc
  sync_clock_test.cc
)
# hal_unit also runs the cases of tests/arm_ports (arm_ports_test_cases): one
# binary under the one ctest name that the tsan preset and scripts select.
target_link_libraries(test_hal PRIVATE mrm_hal mrm_test_inproc_bus arm_ports_test_cases
                      GTest::gtest_main)
add_test(NAME hal_unit COMMAND test_hal)

# SocketCAN against a real interface (MRM_CAN_IFACE, default vcan0). Plain: skips where
# the kernel has no CAN. hal_socketcan_vcan: the same binary inside user-mode Linux with
# vcan0 (tools/with-vcan), so the real code path runs on any machine.
add_executable(test_socketcan socketcan_test.cc)
target_link_libraries(test_socketcan PRIVATE mrm_hal GTest::gtest_main)
add_test(NAME hal_socketcan COMMAND test_socketcan)
mrm_require_with_vcan("hal_socketcan_vcan")
add_test(NAME hal_socketcan_vcan
  COMMAND ${PROJECT_SOURCE_DIR}/tools/with-vcan -- $<TARGET_FILE:test_socketcan>)
set_tests_properties(hal_socketcan_vcan PROPERTIES LABELS hil TIMEOUT 120)

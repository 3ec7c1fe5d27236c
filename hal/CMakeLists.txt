# SPDX-License-Identifier: Apache-2.0
# hal/: the only code that touches the OS. Firmware sees it through firmware/ports/.
add_library(mrm_hal STATIC
  can_error.cc
  monotonic_clock.cc
  socketcan_port.cc
  socketcan_receive.cc
  socketcan_send.cc
  socketcan_state.cc
  rt_setup.cc
  stop_signals.cc
  sync_clock.cc
)
target_include_directories(mrm_hal PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mrm_hal PUBLIC mrm_protocol Threads::Threads)

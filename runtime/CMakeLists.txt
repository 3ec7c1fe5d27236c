# SPDX-License-Identifier: Apache-2.0
# runtime/: what runs a joint module on a host, between the firmware and the
# CAN port: the fixed-rate real-time loop and its lock-free CAN link, the
# lock-step driver, the transmit buffer, the loop's latency statistics and the
# telemetry ring. It knows the firmware and sees the OS only through
# firmware/ports (the HAL implements those); used by mrm-joint,
# mrm-loop-latency and the tests.
add_library(mrm_runtime STATIC lockstep_driver.cc loop_stats.cc realtime_loop.cc telemetry.cc)
target_include_directories(mrm_runtime PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mrm_runtime PUBLIC mrm_module Threads::Threads)

# SPDX-License-Identifier: Apache-2.0
# mrm_arm_ports: the arm's bus(es) as one port (mrm-master, mrm-sim): hal/'s
# sockets routed by the bench's bus plan.
add_library(mrm_arm_ports STATIC arm_ports.cc multi_can_port.cc)
target_include_directories(mrm_arm_ports PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mrm_arm_ports PUBLIC mrm_hal mrm_arm_config)

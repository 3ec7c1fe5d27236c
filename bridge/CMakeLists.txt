# SPDX-License-Identifier: Apache-2.0
# mrm_bridge: the live Foxglove bridge: the arm's buses, decoded
# (trace/wire_json.h), served over the Foxglove WebSocket protocol on
# libwebsockets. tools/mrm_bridge is the program; tested on vcan by
# tests/hil/bus_bridge.sh (hil.bridge_chain6) with the npm client.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LWS REQUIRED IMPORTED_TARGET libwebsockets)
find_package(nlohmann_json REQUIRED)
add_library(mrm_bridge STATIC bus_bridge.cc foxglove_server.cc)
target_include_directories(mrm_bridge PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mrm_bridge PUBLIC mrm_trace mrm_arm_ports mrm_arm_config mrm_hal
                                 PRIVATE mrm_mcap PkgConfig::LWS nlohmann_json::nlohmann_json Threads::Threads)

# SPDX-License-Identifier: Apache-2.0
# mrm_master: the arm's bus master (SYNC, NMT manager, heartbeat consumer,
# EMCY watch, status view) and its loops; tools/mrm_master is the program.
add_library(mrm_master STATIC bus_master.cc master_loops.cc node_player.cc status_view.cc
                              identification_run.cc)
target_include_directories(mrm_master PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mrm_master PUBLIC mrm_protocol mrm_auth mrm_interaction mrm_runtime)

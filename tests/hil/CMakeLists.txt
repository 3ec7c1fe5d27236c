# SPDX-License-Identifier: Apache-2.0
# HIL tests (label "hil"): the real processes (mrm-sim, mrm-joint, mrm-lab
# --bus) and can-utils on vcan0 through tools/with-vcan (natively where the
# kernel has vcan, inside User-mode Linux here). What each proves and how long
# it takes: README.md. Each script runs its in-process reference natively and
# only the bus part under with-vcan.
mrm_require_with_vcan("tests/hil")
add_executable(check_log_against_dbc check_log_against_dbc.cc)
target_link_libraries(check_log_against_dbc PRIVATE mrm_candump mrm_dbc mrm_protocol)

set(_hil ${CMAKE_CURRENT_SOURCE_DIR})
set(_bin ${PROJECT_BINARY_DIR})
# Durations: a bus cycle takes ~6 ms wall in UML (5 frames, 4 process
# wake-ups), so 1 s simulated is ~6-14 s wall. 6 s runs reach past the
# metrics' 5 s settle time and the shifted disturbance events.
foreach(_sit delighting sadness fusion)
  add_test(NAME hil.bitexact.${_sit}
           COMMAND bash ${_hil}/bus_bitexact.sh ${_bin} ${PROJECT_SOURCE_DIR} ${_sit} 6)
  set_tests_properties(hil.bitexact.${_sit} PROPERTIES LABELS hil TIMEOUT 240)
endforeach()
add_test(NAME hil.candump_dbc
         COMMAND bash ${_hil}/bus_candump.sh ${_bin} ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:check_log_against_dbc> 2)
set_tests_properties(hil.candump_dbc PROPERTIES LABELS hil TIMEOUT 180)
# Commissioning on the bus (mrm-master identify): the same identification as
# in-process, a short excitation.
add_test(NAME hil.identify
         COMMAND bash ${_hil}/bus_identify.sh ${_bin} ${PROJECT_SOURCE_DIR})
set_tests_properties(hil.identify PROPERTIES LABELS hil TIMEOUT 1600)
add_test(NAME hil.inject
         COMMAND bash ${_hil}/bus_inject.sh ${_bin} ${PROJECT_SOURCE_DIR} 6)
set_tests_properties(hil.inject PROPERTIES LABELS hil TIMEOUT 240)
# CAN FD: the 6-joint chain on one FD bus, bit-exact, its log against
# config/mrm_fd.dbc and its load against the plan (about 60 s in UML).
add_test(NAME hil.fd_chain6
         COMMAND bash ${_hil}/bus_fd_chain.sh ${_bin} ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:check_log_against_dbc> 2)
# The wall-clock guards of these two (with-vcan --timeout in the scripts, TIMEOUT
# here) only catch a hang: the claims are bit-exactness. Their margin is the
# measured spread: hil.fd_two_buses12 takes 43 s on a quiet host and did not
# finish in 210 s beside two busy processes at load 8 (tools/hil-campaign,
# 2026-12-17); hil.fd_chain6 took 54 s and 178 s.
set_tests_properties(hil.fd_chain6 PROPERTIES LABELS hil TIMEOUT 700)
# Several buses: 12 joints on two CAN FD buses, one SYNC clock, bit-exact;
# the same arm on one bus refused.
add_test(NAME hil.fd_two_buses12
         COMMAND bash ${_hil}/bus_two_fd_buses.sh ${_bin} ${PROJECT_SOURCE_DIR} 1)
set_tests_properties(hil.fd_two_buses12 PROPERTIES LABELS hil TIMEOUT 800)
# The live Foxglove bridge on the 6-joint FD chain, its npm client on every
# channel (about as long as hil.fd_chain6).
add_test(NAME hil.bridge_chain6
         COMMAND bash ${_hil}/bus_bridge.sh ${_bin} ${PROJECT_SOURCE_DIR} 2)
set_tests_properties(hil.bridge_chain6 PROPERTIES LABELS hil TIMEOUT 700)
# Two joints with one node id: both latch duplicate_node, the master halts
# naming node 1; and a killed joint is blamed, not its neighbour's SYNC
# watchdog (about 60 s in UML).
add_test(NAME hil.duplicate_id
         COMMAND bash ${_hil}/bus_duplicate_id.sh ${_bin} ${PROJECT_SOURCE_DIR})
set_tests_properties(hil.duplicate_id PROPERTIES LABELS hil TIMEOUT 500)
# tools/soak, short: 80 s of the 6-joint FD chain with a real-time master and
# two scheduled restarts, 0 anomalies (the hour-long run: docs/soak.md).
add_test(NAME hil.soak_short COMMAND bash ${_hil}/soak_short.sh ${_bin} ${PROJECT_SOURCE_DIR})
set_tests_properties(hil.soak_short PROPERTIES LABELS hil TIMEOUT 400)

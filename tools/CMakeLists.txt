# SPDX-License-Identifier: Apache-2.0
# The programs, one folder each, named after the program; the scripts beside
# them. Programs link libraries, never another program's sources.
foreach(_program mrm_joint mrm_master mrm_sim mrm_lab mrm_trace mrm_loop_analysis
                 mrm_loop_latency mrm_can_latency mrm_mcu_vectors mrm_wire_gen mrm_bridge
                 mrm_peer_bench)
  add_subdirectory(${_program})
endforeach()

# `cmake --build build --target mrm-tools`: the commands only, without the tests
# (what the README's main command needs).
add_custom_target(mrm-tools)
foreach(_t mrm-lab mrm-sim mrm-joint mrm-trace mrm-master mrm-bridge)
  if(TARGET ${_t})
    add_dependencies(mrm-tools ${_t})
  endif()
endforeach()

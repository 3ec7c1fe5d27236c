# SPDX-License-Identifier: Apache-2.0
# The test components, each a folder with a CMakeLists.txt. tests/<X> holds
# the unit tests of library folder <X> (tests/tools/<program>: a program's own
# tests); the others are suites that cut across layers. A listed folder that
# is missing fails the configure.
set(_components
  firmware/control
  firmware/protocol
  firmware/auth
  firmware/module
  firmware/interaction
  cli
  hal
  runtime
  runtime/no_alloc
  master
  master/no_alloc
  arm_config
  arm_ports
  sim_bus
  sim_bus/no_alloc
  loop_analysis
  bench_config
  dbc
  candump
  mcap
  trace
  bridge
  identify
  sweep
  interaction_eval
  tools/gen_family
  tools/mrm_joint
  tools/mrm_lab
  tools/mrm_master
  tools/mrm_sim
  tools/mrm_loop_analysis
  tools/mrm_loop_latency
  tools/mrm_mcu_vectors
  tools/mrm_can_latency
  tools/mrm_trace
  tools/mrm_wire_gen
  tools/mrm_peer_bench
  # The suites across layers.
  architecture
  closed_loop
  dynamics_reference
  second_law
  hil
  hil/faults
  fuzz
  format
  bench
  mcu
  deploy
  with_vcan)

# MRM_SKIP_COMPONENTS (a ;-list of the names above) leaves components out of a
# build (the sanitizer presets), each with the ones under it (hil: hil/faults
# too); a name that is not a component is an error.
foreach(_d IN LISTS MRM_SKIP_COMPONENTS)
  if(NOT _d IN_LIST _components)
    message(FATAL_ERROR "MRM_SKIP_COMPONENTS: '${_d}' is not a test component (tests/CMakeLists.txt)")
  endif()
endforeach()
# Nor may a folder's CMakeLists.txt be left out unnoticed.
file(GLOB_RECURSE _lists RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} */CMakeLists.txt)
foreach(_f IN LISTS _lists)
  get_filename_component(_d ${_f} DIRECTORY)
  if(NOT _d IN_LIST _components AND NOT _d STREQUAL "support")
    message(FATAL_ERROR "tests/${_f}: not a listed test component (tests/CMakeLists.txt)")
  endif()
endforeach()

# Shared test support first: the components link its targets.
add_subdirectory(support)
foreach(_d IN LISTS _components)
  set(_skip FALSE)
  foreach(_s IN LISTS MRM_SKIP_COMPONENTS)
    string(FIND "${_d}/" "${_s}/" _at)
    if(_at EQUAL 0)
      set(_skip TRUE)
    endif()
  endforeach()
  if(NOT _skip)
    add_subdirectory(${_d})
  endif()
endforeach()

# SPDX-License-Identifier: Apache-2.0
cmake_minimum_required(VERSION 3.25)
project(mrm_adrc VERSION 0.1.0 LANGUAGES CXX)

# Decentralized robust ADRC for modular robot manipulator joint modules.
# One folder per library, named as its target; the README's folder map draws
# the layers. firmware/ knows nothing of Linux; tools/ holds programs only.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(MRM_WERROR "Treat warnings as errors (CI)" OFF)
add_compile_options(-Wall -Wextra -Wpedantic)
if(MRM_WERROR)
  add_compile_options(-Werror)
endif()

# The Cortex-M7 cross build (the `mcu` preset, firmware/mcu/README.md): only
# firmware/ and its test images, none of the host's libraries.
option(MRM_MCU "Cross-build firmware/ for the Cortex-M7 (firmware/mcu)" OFF)
if(MRM_MCU)
  include(firmware/mcu/mcu_build.cmake)
  return()
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 CONFIG QUIET)
find_package(Threads REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(fmt REQUIRED)
# mbedTLS's crypto library (AES-128-CMAC for firmware/auth): Debian ships no
# CMake package for it, so its header and library are found by name.
find_path(MRM_MBEDTLS_INCLUDE mbedtls/cmac.h)
find_library(MRM_MBEDCRYPTO mbedcrypto)
if(NOT MRM_MBEDTLS_INCLUDE OR NOT MRM_MBEDCRYPTO)
  message(FATAL_ERROR "firmware/auth needs mbedTLS (Debian libmbedtls-dev): run tools/setup-deps.sh")
endif()

enable_testing()
# `cmake --install` and the package install what is built (deploy/); they do
# not build every test first.
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY TRUE)

# The folders, bottom up: each depends only on folders listed before it.
set(_layers
  firmware       # the control core, protocol and module state machine (no OS)
  cli            # the programs' argument layer: ranges, paths, choices, exit 2
  hal            # SocketCAN, clocks, real-time setup: the only code that touches the OS
  runtime        # a joint module's fixed-rate loop on a host
  master         # the bus master: SYNC, NMT, heartbeats, EMCY
  arm_config     # the arm's deployment configuration: bus, joints, controller, safety
  arm_ports      # the arm's bus(es) as one port (hal + arm_config)
  sim_bus        # the simulated bench: plant, sensors, contacts, metrics
  mujoco_peer    # the arms as MuJoCo models: the plant's reference and its peer
  loop_analysis  # the linearised closed loop and the family margins
  bench_config   # the bench's configuration: the arm's, plus the plant (sim_bus)
  dbc            # DBC parser
  candump        # can-utils log lines
  mcap           # the MCAP file format (writer)
  trace          # decode, analyse, re-simulate traces
  bridge         # the live Foxglove bridge (WebSocket)
  identify       # a module identified from its trace; its gains tuned
  lab            # runs over the bus, bench selection
  sweep          # many benches in parallel
  interaction_eval  # contact detection scored: the monitor against the momentum observer
  tools          # the programs and scripts
  deploy         # installation and the Debian packages
  tests)
foreach(_layer IN LISTS _layers)
  add_subdirectory(${_layer})
endforeach()

cmake_minimum_required(VERSION 3.25)
project(mrm_adrc VERSION 0.1.0 LANGUAGES CXX)

# Decentralized robust ADRC for modular robot manipulator joint modules.
# Layers (the tree shows the architecture): firmware -> hal -> bus <- sim_bus,
# tools on top; runtime/ runs the firmware on a host. firmware/ knows nothing
# of Linux.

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

enable_testing()
# `cmake --install` and the package install what is built (deploy/); they do
# not build every test first.
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY TRUE)

# Layers, bottom up. A folder another engineer has not written yet is skipped.
foreach(_layer firmware hal runtime sim_bus tools deploy tests)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_layer}/CMakeLists.txt)
    add_subdirectory(${_layer})
  endif()
endforeach()

# SPDX-License-Identifier: Apache-2.0
# Included by the top-level CMakeLists.txt when MRM_MCU=ON (with
# toolchain-cortex-m7.cmake): the firmware libraries exactly as the host
# builds them (firmware/CMakeLists.txt), with the images of firmware/mcu.
# Eigen is header-only: the host's headers, fixed-size only (no allocation).
find_path(MRM_EIGEN_INCLUDE Eigen/Core PATHS /usr/include/eigen3 NO_CMAKE_FIND_ROOT_PATH
          NO_DEFAULT_PATH REQUIRED)
add_library(Eigen3::Eigen INTERFACE IMPORTED)
# EIGEN_NO_MALLOC: Eigen asserts (at compile time where it can) that nothing allocates.
target_include_directories(Eigen3::Eigen SYSTEM INTERFACE ${MRM_EIGEN_INCLUDE})
target_compile_definitions(Eigen3::Eigen INTERFACE EIGEN_NO_MALLOC EIGEN_NO_DEBUG)
# Per-function stack frames (.su) and the call graph with them (.ci) for
# firmware/mcu/stack_depth.py (firmware/mcu/README.md).
add_compile_options(-fstack-usage -fcallgraph-info=su)
add_subdirectory(firmware)

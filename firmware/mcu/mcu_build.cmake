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
# mbedTLS for firmware/auth: the sources of Debian's mbedtls source package,
# which tools/setup-deps.sh fetches (apt-get source) into /usr/src/mbedtls.
enable_language(C)
file(GLOB _mrm_mbedtls_dirs /usr/src/mbedtls/mbedtls-*)
set(MRM_MBEDTLS_SOURCE "" CACHE PATH "Debian's mbedtls source tree (apt-get source mbedtls)")
if(NOT MRM_MBEDTLS_SOURCE AND _mrm_mbedtls_dirs)
  list(GET _mrm_mbedtls_dirs 0 _mrm_first)
  set(MRM_MBEDTLS_SOURCE ${_mrm_first} CACHE PATH "" FORCE)
endif()
if(NOT EXISTS "${MRM_MBEDTLS_SOURCE}/library/cmac.c")
  message(FATAL_ERROR "firmware/auth on the MCU needs Debian's mbedtls sources under "
                      "/usr/src/mbedtls (or -DMRM_MBEDTLS_SOURCE=): run tools/setup-deps.sh")
endif()
set(MRM_MBEDTLS_MCU_SOURCES)
foreach(_f aes cipher cipher_wrap cmac platform platform_util)
  list(APPEND MRM_MBEDTLS_MCU_SOURCES ${MRM_MBEDTLS_SOURCE}/library/${_f}.c)
endforeach()
# Per-function stack frames (.su) and the call graph with them (.ci) for
# firmware/mcu/stack_depth.py (firmware/mcu/README.md).
add_compile_options(-fstack-usage -fcallgraph-info=su)
add_subdirectory(firmware)

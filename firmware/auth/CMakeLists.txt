# SPDX-License-Identifier: Apache-2.0
# mrm_auth: authenticated frames on CAN FD (SecOC style): AES-128-CMAC from
# mbedTLS behind cmac.h, the frame layouts of the wire table (secoc.h).
# MCU-portable like mrm_protocol: the host links Debian's libmbedcrypto
# (MRM_MBEDCRYPTO, found by the root CMakeLists.txt), the Cortex-M7 image the
# same sources built from Debian's source package (firmware/mcu).
add_library(mrm_auth STATIC
  cmac.cc
  secoc.cc
  session.cc
)
target_include_directories(mrm_auth PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mrm_auth PUBLIC mrm_protocol)
if(MRM_MCU)
  # The sources of Debian's mbedtls package (firmware/mcu/mcu_build.cmake
  # finds them), compiled here with the image's own configuration.
  target_sources(mrm_auth PRIVATE mcu_platform.cc ${MRM_MBEDTLS_MCU_SOURCES})
  target_include_directories(mrm_auth SYSTEM PRIVATE ${MRM_MBEDTLS_SOURCE}/include)
  target_compile_definitions(
    mrm_auth PRIVATE MBEDTLS_CONFIG_FILE="${CMAKE_CURRENT_SOURCE_DIR}/mbedtls_mcu_config.h")
  set_source_files_properties(${MRM_MBEDTLS_MCU_SOURCES} PROPERTIES COMPILE_OPTIONS "-w")
else()
  target_include_directories(mrm_auth SYSTEM PRIVATE ${MRM_MBEDTLS_INCLUDE})
  target_link_libraries(mrm_auth PRIVATE ${MRM_MBEDCRYPTO})
endif()
target_compile_options(mrm_auth PRIVATE -fno-exceptions -fno-rtti)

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
target_include_directories(mrm_auth SYSTEM PRIVATE ${MRM_MBEDTLS_INCLUDE})
target_link_libraries(mrm_auth PUBLIC mrm_protocol PRIVATE ${MRM_MBEDCRYPTO})
target_compile_options(mrm_auth PRIVATE -fno-exceptions -fno-rtti)

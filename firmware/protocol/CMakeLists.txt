# SPDX-License-Identifier: Apache-2.0
# mrm_protocol: the wire protocol (frames, E2E, quantization), shared by the
# firmware, the simulator and the tools. MCU-portable: built without
# exceptions and RTTI so a throw or typeid on this path fails to compile.
add_library(mrm_protocol STATIC
  codec.cc
  codec_status.cc
  codec_motor.cc
  codec_contact.cc
  e2e.cc
  enums.cc
  quantize.cc
)
target_include_directories(mrm_protocol PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(mrm_protocol PUBLIC cxx_std_17)
# -ffp-contract=off: no FMA fusion, so quantization is bit-identical across
# targets and translation units (the simulator relies on it).
target_compile_options(mrm_protocol PRIVATE -fno-exceptions -fno-rtti -ffp-contract=off)

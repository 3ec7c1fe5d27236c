# SPDX-License-Identifier: Apache-2.0
# The joint module firmware: state machine, supervision, law, frames.
add_library(mrm_module STATIC joint_module.cc joint_module_frames.cc joint_module_motor.cc
                              safety_params.cc excitation.cc identification_mode.cc
                              joint_module_identification.cc)
target_include_directories(mrm_module PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mrm_module PUBLIC mrm_control mrm_interaction mrm_protocol mrm_auth)
target_compile_options(mrm_module PRIVATE -fno-exceptions -fno-rtti -ffp-contract=off)

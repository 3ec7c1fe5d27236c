# SPDX-License-Identifier: Apache-2.0
# mrm_interaction: the joint's contact monitor and yielding policy
# (docs/interaction.md). Firmware: no heap, no exceptions, no OS.
add_library(mrm_interaction STATIC contact_monitor.cc interaction_params.cc yield_policy.cc)
target_include_directories(mrm_interaction PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mrm_interaction PUBLIC mrm_control)
target_compile_options(mrm_interaction PRIVATE -fno-exceptions -fno-rtti -ffp-contract=off)

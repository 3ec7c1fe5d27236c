# SPDX-License-Identifier: Apache-2.0
# mrm_control: the control law (ADRC, baselines, friction, TSM, ESO) and its
# parameter tables.
add_library(mrm_control STATIC
  adrc_controller.cc
  baseline_controller.cc
  elementary.cc
  friction_compensation.cc
  robust_friction_law.cc
  joint_controller.cc
  joint_params.cc
  joint_params_check.cc
  terminal_sliding_mode.cc
  trajectory.cc
)
target_include_directories(mrm_control PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mrm_control PUBLIC Eigen3::Eigen)
# Exceptions cannot be thrown from the firmware: compile it as an MCU would.
# -ffp-contract=off: no FMA fusion, so the law computes the same bits on every
# target (the Cortex-M7 build is checked against the host: firmware/mcu).
target_compile_options(mrm_control PRIVATE -fno-exceptions -ffp-contract=off)

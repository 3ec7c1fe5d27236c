# The per-joint firmware: knows nothing of Linux. No heap, no exceptions, no OS
# calls on the control path; fixed-size Eigen.
add_library(mrm_control STATIC
  control/adrc_controller.cc
  control/baseline_controller.cc
  control/elementary.cc
  control/friction_compensation.cc
  control/robust_friction_law.cc
  control/joint_controller.cc
  control/joint_params.cc
  control/joint_params_check.cc
  control/terminal_sliding_mode.cc
  control/trajectory.cc
)
target_include_directories(mrm_control PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mrm_control PUBLIC Eigen3::Eigen)
# Exceptions cannot be thrown from the firmware: compile it as an MCU would.
# -ffp-contract=off: no FMA fusion, so the law computes the same bits on every
# target (the Cortex-M7 build is checked against the host: firmware/mcu).
target_compile_options(mrm_control PRIVATE -fno-exceptions -ffp-contract=off)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/protocol/CMakeLists.txt)
  add_subdirectory(protocol)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/module/CMakeLists.txt)
  add_subdirectory(module)
endif()

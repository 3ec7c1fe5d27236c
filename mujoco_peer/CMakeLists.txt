# SPDX-License-Identifier: Apache-2.0
# The project's arms as MuJoCo models (Debian libmujoco-dev, tools/setup-deps.sh):
# the independent reference of the plant's rigid-body terms
# (tests/dynamics_reference) and the peer simulator of mrm-peer-bench. The
# header and library are found directly: Debian's mujocoConfig.cmake names an
# include folder (libqhull_r) that the package does not install.
find_path(MRM_MUJOCO_INCLUDE mujoco/mujoco.h)
find_library(MRM_MUJOCO_LIBRARY mujoco)
if(NOT MRM_MUJOCO_INCLUDE OR NOT MRM_MUJOCO_LIBRARY)
  message(FATAL_ERROR "mujoco_peer needs MuJoCo (Debian libmujoco-dev): run tools/setup-deps.sh")
endif()
add_library(mrm_mujoco_peer mjcf.cc mujoco_arm.cc peer_run.cc)
target_include_directories(mrm_mujoco_peer PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(mrm_mujoco_peer SYSTEM PUBLIC ${MRM_MUJOCO_INCLUDE})
target_link_libraries(mrm_mujoco_peer PUBLIC mrm_sim_bus ${MRM_MUJOCO_LIBRARY})

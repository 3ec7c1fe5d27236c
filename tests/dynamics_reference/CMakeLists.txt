# SPDX-License-Identifier: Apache-2.0
# The plant's rigid-body terms against independent implementations: Orocos
# KDL (Debian liborocos-kdl-dev) for the links, the Lagrangian of their
# energy for the rotors (kdl_reference_test.cc), and MuJoCo (Debian
# libmujoco-dev, through mujoco_peer/) for the links, the armature and the
# forward dynamics (mujoco_reference_test.cc). tools/setup-deps.sh installs both.
find_package(orocos_kdl)
if(NOT orocos_kdl_FOUND)
  message(FATAL_ERROR "tests/dynamics_reference needs Orocos KDL (Debian liborocos-kdl-dev): "
                      "run tools/setup-deps.sh")
endif()
include(GoogleTest)
add_executable(dynamics_reference_tests kdl_reference_test.cc mujoco_reference_test.cc
                                        mujoco_trajectory_test.cc)
target_include_directories(dynamics_reference_tests SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(dynamics_reference_tests PRIVATE mrm_sim_bus mrm_mujoco_peer
                      ${orocos_kdl_LIBRARIES} GTest::gtest_main)
gtest_discover_tests(dynamics_reference_tests TEST_PREFIX "dynamics." DISCOVERY_TIMEOUT 30)

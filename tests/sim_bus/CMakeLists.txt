# SPDX-License-Identifier: Apache-2.0
# Unit tests of the simulated bench (sim_bus/).
include(GoogleTest)

# The simulated plant: physics against independent closed forms (energy,
# sensor torque, gravity, spring -> rigid, n = 6 mass matrix), arms with
# alternating axes against Lagrange's equations of their energy, the elementary
# functions and disturbance lookup against references, and the substep
# convergence of the ADRC runs' metrics (control-law.md's accuracy criterion).
# And the spring sensor's ROS2 step against RK4 at a fine step, on the shipped
# spring member's plant (spring_rosenbrock_test.cc).
add_executable(plant_physics_tests plant_physics_test.cc arm_axes_test.cc friction_drift_test.cc
                                   spring_rosenbrock_test.cc)
target_link_libraries(plant_physics_tests PRIVATE mrm_sim_bus mrm_bench_config GTest::gtest_main)
target_compile_definitions(plant_physics_tests PRIVATE MRM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(plant_physics_tests PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
gtest_discover_tests(plant_physics_tests TEST_PREFIX "plant." DISCOVERY_TIMEOUT 30)

add_executable(plant_substep_convergence_test substep_convergence_test.cc)
target_link_libraries(plant_substep_convergence_test PRIVATE mrm_sim_bus mrm_bench_config GTest::gtest_main)
target_compile_definitions(plant_substep_convergence_test PRIVATE MRM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(plant_substep_convergence_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
gtest_discover_tests(plant_substep_convergence_test TEST_PREFIX "plant." DISCOVERY_TIMEOUT 30
                     PROPERTIES TIMEOUT 300 LABELS slow)

# The bench metrics (sim_bus/metrics) on synthetic signals.
add_executable(metrics_tests oscillation_test.cc metric_definitions_test.cc)
target_link_libraries(metrics_tests PRIVATE mrm_sim_bus GTest::gtest_main)
gtest_discover_tests(metrics_tests PROPERTIES TIMEOUT 60 DISCOVERY_TIMEOUT 60)

# mrm-sim --modules-only (sim_bus/modules_only.h) waits for the master. Its
# ctest names are faults.driver.*: the tsan preset selects them by name.
add_executable(sim_master_wait_tests sim_master_wait_test.cc)
target_link_libraries(sim_master_wait_tests PRIVATE mrm_sim_bus mrm_bench_config GTest::gtest_main)
target_compile_definitions(sim_master_wait_tests PRIVATE MRM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(sim_master_wait_tests PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
gtest_discover_tests(sim_master_wait_tests TEST_PREFIX "faults.driver." DISCOVERY_TIMEOUT 30)

# The time series' number formatting against std::to_chars (shortest_double_test.cc).
add_executable(shortest_double_tests shortest_double_test.cc)
target_link_libraries(shortest_double_tests PRIVATE mrm_sim_bus GTest::gtest_main)
gtest_discover_tests(shortest_double_tests TEST_PREFIX "plant." DISCOVERY_TIMEOUT 30)

# The motors' need for a bench's trajectories (sim_bus/torque_need.h): the
# inverse dynamics against the plant open loop, the 12-joint chain within
# tau_max, the largest amplitude factor at its bound.
add_executable(torque_need_tests torque_need_test.cc)
target_link_libraries(torque_need_tests PRIVATE mrm_sim_bus mrm_bench_config GTest::gtest_main)
target_compile_definitions(torque_need_tests PRIVATE MRM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(torque_need_tests TEST_PREFIX "sim_bus." DISCOVERY_TIMEOUT 30)
# The simulated amplifier's refusal of two controllers on one joint.
add_executable(endpoint_tests endpoint_doubled_test.cc endpoint_plausibility_test.cc)
target_link_libraries(endpoint_tests PRIVATE mrm_sim_bus GTest::gtest_main)
gtest_discover_tests(endpoint_tests TEST_PREFIX "sim_bus." DISCOVERY_TIMEOUT 30)

# The fault matrix's attackers in process, authentication off and on.
add_executable(intruder_tests intruder_test.cc)
target_link_libraries(intruder_tests PRIVATE mrm_sim_bus mrm_bench_config GTest::gtest_main)
target_compile_definitions(intruder_tests PRIVATE MRM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(intruder_tests TEST_PREFIX "sim_bus." PROPERTIES TIMEOUT 300
                     DISCOVERY_TIMEOUT 60)

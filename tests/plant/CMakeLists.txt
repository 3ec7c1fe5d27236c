# The simulated plant: physics against independent closed forms (energy,
# sensor torque, gravity, spring -> rigid, n = 6 mass matrix), arms with
# alternating axes against Lagrange's equations of their energy, the elementary
# functions and disturbance lookup against references, and the substep
# convergence of the ADRC runs' metrics (control-law.md's accuracy criterion).
include(GoogleTest)

add_executable(plant_physics_tests test_plant_physics.cc test_arm_axes.cc)
target_link_libraries(plant_physics_tests PRIVATE mrm_sim_bus GTest::gtest_main)
set_target_properties(plant_physics_tests PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
gtest_discover_tests(plant_physics_tests TEST_PREFIX "plant." DISCOVERY_TIMEOUT 30)

add_executable(plant_substep_convergence_test test_substep_convergence.cc)
target_link_libraries(plant_substep_convergence_test PRIVATE mrm_sim_bus mrm_bench_config GTest::gtest_main)
target_compile_definitions(plant_substep_convergence_test PRIVATE MRM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(plant_substep_convergence_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
gtest_discover_tests(plant_substep_convergence_test TEST_PREFIX "plant." DISCOVERY_TIMEOUT 30
                     PROPERTIES TIMEOUT 300 LABELS slow)

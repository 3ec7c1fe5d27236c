# Safety faults of the joint module.
#  - faults.module.*: the state machine in process, against a capture port.
#  - faults.vcan.*: the real processes (mrm-sim, mrm-joint) on vcan0 through
#    tools/with-vcan (inside user-mode Linux on a kernel without CAN), label
#    hil; each case asserts states, frames (candump) and times.
include(GoogleTest)

add_executable(faults_module_tests test_joint_module.cc)
target_link_libraries(faults_module_tests PRIVATE mrm_module mrm_sim mrm_config GTest::gtest_main)
target_compile_definitions(faults_module_tests PRIVATE MRM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(faults_module_tests PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
gtest_discover_tests(faults_module_tests TEST_PREFIX "faults.module." DISCOVERY_TIMEOUT 30)

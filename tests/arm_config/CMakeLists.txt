# SPDX-License-Identifier: Apache-2.0
# arm_config: the deployed programs' loader against the bench's on the shipped
# files, its own refusals, and the bench-only key list against the plant's tables.
add_executable(arm_config_tests arm_loader_test.cc key_file_test.cc epoch_file_test.cc)
target_link_libraries(arm_config_tests PRIVATE mrm_arm_config mrm_bench_config GTest::gtest_main)
target_compile_definitions(arm_config_tests PRIVATE MRM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
include(GoogleTest)
gtest_discover_tests(arm_config_tests TEST_PREFIX arm_config. DISCOVERY_TIMEOUT 60)

# SPDX-License-Identifier: Apache-2.0
# Tests of identify/: the fit on synthetic data, the identification of family
# members in-process against their true values, the refusals.
include(GoogleTest)

add_executable(identify_tests friction_fit_test.cc family_accuracy_test.cc bad_input_test.cc
                              tuning_test.cc unidentified_bench_test.cc)
target_link_libraries(identify_tests PRIVATE mrm_identify mrm_lab mrm_bench_config
                      GTest::gtest_main)
target_compile_definitions(identify_tests PRIVATE MRM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(identify_tests TEST_PREFIX "identify." DISCOVERY_TIMEOUT 30)

# Tracking with the identified estimates against the true ones: every
# situation in full on three members (about a minute).
add_executable(identify_tracking_tests tracking_test.cc)
target_link_libraries(identify_tracking_tests PRIVATE mrm_identify mrm_lab mrm_bench_config
                      GTest::gtest_main)
target_compile_definitions(identify_tracking_tests PRIVATE MRM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(identify_tracking_tests TEST_PREFIX "identify." DISCOVERY_TIMEOUT 30
                     PROPERTIES LABELS slow TIMEOUT 600)

# SPDX-License-Identifier: Apache-2.0
# The bench loader (bench_config/): a config file with a missing, unknown or
# out-of-range key fails to load with a message naming the file and the key;
# the family-margin cache (margin_cache_test.cc).
add_executable(bench_config_tests config_errors_test.cc margin_cache_test.cc)
target_link_libraries(bench_config_tests PRIVATE mrm_bench_config GTest::gtest_main)
target_compile_definitions(bench_config_tests PRIVATE MRM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
include(GoogleTest)
gtest_discover_tests(bench_config_tests PROPERTIES TIMEOUT 600 DISCOVERY_TIMEOUT 60)

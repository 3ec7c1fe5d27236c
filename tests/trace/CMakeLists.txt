# SPDX-License-Identifier: Apache-2.0
# Unit tests of trace/. The program's tests on traces: tests/tools/mrm_trace.
include(GoogleTest)

# mrm-trace inject's plan parser.
add_executable(inject_plan_tests inject_plan_test.cc)
target_link_libraries(inject_plan_tests PRIVATE mrm_trace GTest::gtest_main)
gtest_discover_tests(inject_plan_tests TEST_PREFIX "trace." DISCOVERY_TIMEOUT 30)

# The bus planning of `mrm-trace busload --config` (trace/busload.h).
add_executable(busload_plan_test busload_plan_test.cc)
target_link_libraries(busload_plan_test PRIVATE mrm_trace mrm_bench_config GTest::gtest_main)
target_compile_definitions(busload_plan_test PRIVATE MRM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(busload_plan_test TEST_PREFIX "trace." DISCOVERY_TIMEOUT 30)

# SPDX-License-Identifier: Apache-2.0
# Unit tests of the contact monitor and the yielding policy
# (firmware/interaction) on synthetic signals (ctest interaction.*).
include(GoogleTest)

add_executable(interaction_tests contact_monitor_test.cc yield_policy_test.cc)
target_link_libraries(interaction_tests PRIVATE mrm_interaction GTest::gtest_main)
set_target_properties(interaction_tests PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
gtest_discover_tests(interaction_tests TEST_PREFIX "interaction." DISCOVERY_TIMEOUT 30)

# Own binary: it links the allocation interposer (tests/support) to count
# allocations and locks around the real-time calls.
add_executable(interaction_alloc_test alloc_test.cc)
target_link_libraries(interaction_alloc_test PRIVATE mrm_interaction mrm_test_alloc_interposer
                      GTest::gtest_main)
gtest_discover_tests(interaction_alloc_test TEST_PREFIX "interaction." DISCOVERY_TIMEOUT 30)

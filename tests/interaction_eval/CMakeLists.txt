# SPDX-License-Identifier: Apache-2.0
# Tests of interaction_eval/: the scoring on synthetic series with known
# answers, the randomised contacts, the momentum observer on a known rotor.
include(GoogleTest)

add_executable(interaction_eval_tests scoring_test.cc random_contacts_test.cc
                                      momentum_observer_test.cc)
target_link_libraries(interaction_eval_tests PRIVATE mrm_interaction_eval GTest::gtest_main)
gtest_discover_tests(interaction_eval_tests TEST_PREFIX "interaction_eval." DISCOVERY_TIMEOUT 30)

# mrm-lab interaction end to end on a short run (short_run.sh says what it asserts).
add_test(NAME interaction_eval.short_run
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/short_run.sh $<TARGET_FILE:mrm-lab>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(interaction_eval.short_run PROPERTIES TIMEOUT 300)

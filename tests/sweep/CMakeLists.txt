# SPDX-License-Identifier: Apache-2.0
# mrm-lab sweep / check (sweep/) on the module family (config/family; its
# generator's tests: tests/tools/gen_family).
set(_lab $<TARGET_FILE:mrm-lab>)
# The criteria on hand-made summaries: PASS, each kind of FAIL, VOID, known failures
# (ceilings, baselines only), bad input.
add_test(NAME sweep.check_criteria
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_criteria.sh ${_lab}
                 ${CMAKE_CURRENT_SOURCE_DIR}/make_summary.py ${PROJECT_SOURCE_DIR})
# Threads share nothing: --jobs 1 and --jobs 2 give the same figures, bit for bit;
# every family bench loads and runs.
add_test(NAME sweep.jobs_agree
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/jobs_agree.sh ${_lab} ${PROJECT_SOURCE_DIR})
set_tests_properties(sweep.check_criteria sweep.jobs_agree PROPERTIES TIMEOUT 300)
# The family's acceptance run: the whole family but its open members
# (config/family/open_members.txt, printed as LEFT OUT), 3 situations x 3 controllers
# x 120 s, then --check against config/family/known_failures.txt (each with its
# reason; a listed one that passes fails too). Long (minutes): run alone with
# `ctest -L family -LE open`; tools/run-tests.sh runs it as its own step.
set(_family ${PROJECT_SOURCE_DIR}/config/family)
add_test(NAME family.sweep_check
         COMMAND ${_lab} sweep --family ${_family} --check --quiet
                 --exclude-file ${_family}/open_members.txt
                 --known-failures ${_family}/known_failures.txt
                 --out ${CMAKE_CURRENT_BINARY_DIR}/family_sweep)
set_tests_properties(family.sweep_check PROPERTIES LABELS family TIMEOUT 1800 RUN_SERIAL TRUE)
# The open members alone, with the same check: red while the law fails them (label
# open: a claim an open issue has not met yet; `ctest -L open`); green once it is met.
add_test(NAME family.open_members
         COMMAND ${_lab} sweep --family ${_family} --check --quiet
                 --only-file ${_family}/open_members.txt
                 --known-failures ${_family}/known_failures.txt
                 --out ${CMAKE_CURRENT_BINARY_DIR}/family_open)
set_tests_properties(family.open_members PROPERTIES LABELS "family;open" TIMEOUT 1800
                                                    RUN_SERIAL TRUE)

# SPDX-License-Identifier: Apache-2.0
mrm_require_programs("format.clang_format" clang-format=clang-format)
add_test(NAME format.clang_format COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_format.sh ${PROJECT_SOURCE_DIR})
# A lint, not a timing claim: one clang-format per file takes 30 s on an idle
# 2-core machine and was seen past 120 s beside a loaded build.
set_tests_properties(format.clang_format PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
# Every source file, build file and script names its license (LICENSE) by SPDX tag.
add_test(NAME format.spdx_headers COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_spdx.sh ${PROJECT_SOURCE_DIR})
# The hard-real-time naming convention at the loops' call sites (docs/hard-real-time.md).
mrm_require_python("tests/format")
add_test(NAME format.hrt_call_sites
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_hrt_calls.py ${PROJECT_SOURCE_DIR})
add_test(NAME format.hrt_call_sites_self_test
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_hrt_calls.py --self-test)
# The documents: every relative link of the tracked Markdown files resolves (file and
# heading); the README stays a front door (<= 250 lines, no dated line) and no file
# but CHANGELOG.md names a numbered issue.
add_test(NAME format.doc_links
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_docs.py links ${PROJECT_SOURCE_DIR})
add_test(NAME format.readme_front_door
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_docs.py front-door
                 ${PROJECT_SOURCE_DIR})
add_test(NAME format.doc_checks_self_test
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_docs.py --self-test)
# And it still fails on a violation: a fixture with an hrt_ function calling grow().
add_test(NAME format.hrt_call_sites_rejects_bad_call
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hrt_rejects_fixture.sh ${Python3_EXECUTABLE}
                 ${CMAKE_CURRENT_SOURCE_DIR}/check_hrt_calls.py ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/hrt_bad_call.cc grow)

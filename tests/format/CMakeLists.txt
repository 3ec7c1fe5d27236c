add_test(NAME format.clang_format COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_format.sh ${PROJECT_SOURCE_DIR})
# A lint, not a timing claim: one clang-format per file takes 30 s on an idle
# 2-core machine and was seen past 120 s beside a loaded build.
set_tests_properties(format.clang_format PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)

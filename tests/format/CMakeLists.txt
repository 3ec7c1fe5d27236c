add_test(NAME format.clang_format COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_format.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(format.clang_format PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)

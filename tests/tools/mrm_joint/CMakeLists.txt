# SPDX-License-Identifier: Apache-2.0
# mrm-joint on bad input: bad_input.txt (tests/support/CMakeLists.txt).
mrm_bad_input_test(joint mrm-joint)
# Its own key file and kept epoch, and mrm-master's boot count (key_file_test.sh).
if(TARGET mrm-joint AND TARGET mrm-master)
  add_test(NAME joint.key_file
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/key_file_test.sh ${PROJECT_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(joint.key_file PROPERTIES TIMEOUT 300)
endif()

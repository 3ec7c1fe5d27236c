# SPDX-License-Identifier: Apache-2.0
# `mrm-lab params` prints every declared table whole (it once read each
# table's size before fetching the table: no controller rows, a crash after).
add_test(NAME lab.params_lists_every_table
         COMMAND sh -c "out=$($<TARGET_FILE:mrm-lab> params) || exit 1; echo \"$out\" | grep -q '^| `eso_omega0_rad_s`' && echo \"$out\" | grep -q '^| `stiction_v_rad_s`' && test $(echo \"$out\" | grep -c '^| `') -ge 60")
# Bad input: every row of bad_input.txt exits with its status and names the
# flag, the value and the reason (tests/support/bad_input_table.sh).
add_test(NAME lab.bad_input
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/support/bad_input_table.sh $<TARGET_FILE:mrm-lab>
                 ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.txt ${PROJECT_SOURCE_DIR})
set_tests_properties(lab.bad_input PROPERTIES TIMEOUT 300)

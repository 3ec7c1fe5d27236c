# SPDX-License-Identifier: Apache-2.0
# `mrm-lab params` prints every declared table whole (it once read each
# table's size before fetching the table: no controller rows, a crash after).
add_test(NAME lab.params_lists_every_table
         COMMAND sh -c "out=$($<TARGET_FILE:mrm-lab> params) || exit 1; echo \"$out\" | grep -q '^| `eso_omega0_rad_s`' && echo \"$out\" | grep -q '^| `stiction_v_rad_s`' && test $(echo \"$out\" | grep -c '^| `') -ge 60")
# Bad input: bad_input.txt (tests/support/CMakeLists.txt).
mrm_bad_input_test(lab mrm-lab)

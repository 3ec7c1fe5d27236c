# SPDX-License-Identifier: Apache-2.0
# mrm-mcu-vectors on bad input: bad_input.txt (tests/support/CMakeLists.txt).
mrm_bad_input_test(mcu_vectors mrm-mcu-vectors)

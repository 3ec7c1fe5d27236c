# SPDX-License-Identifier: Apache-2.0
# mrm-master on bad input: bad_input.txt (tests/support/CMakeLists.txt).
mrm_bad_input_test(master mrm-master)

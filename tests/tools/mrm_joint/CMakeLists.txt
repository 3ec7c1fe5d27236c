# SPDX-License-Identifier: Apache-2.0
# mrm-joint on bad input: bad_input.txt (tests/support/CMakeLists.txt).
mrm_bad_input_test(joint mrm-joint)

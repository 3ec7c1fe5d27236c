# SPDX-License-Identifier: Apache-2.0
# mrm-can-latency on bad input: bad_input.txt (tests/support/CMakeLists.txt).
mrm_bad_input_test(can_latency mrm-can-latency)

# SPDX-License-Identifier: Apache-2.0
# mrm-loop-latency on bad input: bad_input.txt (tests/support/CMakeLists.txt).
mrm_bad_input_test(loop_latency mrm-loop-latency)

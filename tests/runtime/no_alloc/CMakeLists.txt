# SPDX-License-Identifier: Apache-2.0
# mrm-joint's real-time loop allocates nothing, takes no mutex and writes
# nothing from its thread (mrm_rt_test: tests/support). A real 1 kHz loop: run
# alone, not beside other tests competing for the two cores (its
# fault-sequence checks assume the loop keeps time).
mrm_rt_test(rt_loop_no_alloc_test loop_no_alloc_test.cc PROPERTIES TIMEOUT 60 RUN_SERIAL TRUE)

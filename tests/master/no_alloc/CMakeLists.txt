# SPDX-License-Identifier: Apache-2.0
# mrm-master's SYNC loops, both clocks, allocate nothing, take no mutex and
# write nothing from their thread (mrm_rt_test: tests/support): a real 1 ms
# loop in the real-time runs.
mrm_rt_test(rt_master_loops_no_alloc_test master_loops_no_alloc_test.cc PROPERTIES TIMEOUT 60)
target_link_libraries(rt_master_loops_no_alloc_test PRIVATE mrm_master)

# SPDX-License-Identifier: Apache-2.0
# The simulated modules' cycle loop (mrm-sim --modules-only), once its run is
# set up, allocates nothing, takes no mutex and writes nothing from its thread
# (mrm_rt_test: tests/support): its answer to SYNC is timed by the joints'
# sensor deadline.
mrm_rt_test(rt_sim_modules_no_alloc_test sim_modules_no_alloc_test.cc PROPERTIES TIMEOUT 120)

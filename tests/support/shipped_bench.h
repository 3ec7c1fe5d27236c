// SPDX-License-Identifier: Apache-2.0
// The shipped two-joint bench (config/bench_2joint.yaml) that many tests run
// against, and the module config of its first joint as they use it. The
// test's target defines MRM_SOURCE_DIR and links mrm_bench_config.
#ifndef MRM_TESTS_SUPPORT_SHIPPED_BENCH_H_
#define MRM_TESTS_SUPPORT_SHIPPED_BENCH_H_

#include <gtest/gtest.h>

#include <string>

#include "bench_config/bench_loader.h"
#include "firmware/module/joint_module.h"
#include "sim_bus/lockstep_runner.h"

namespace mrm::test {

// Loads the bench into *bench; a failure carries the loader's message.
inline ::testing::AssertionResult LoadShippedBench(sim::BenchConfig* bench) {
  std::string error;
  if (config::load_bench(MRM_SOURCE_DIR "/config/bench_2joint.yaml", bench, &error)) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << error;
}

// Joint 1 (index 0) in the "delighting" situation under ADRC.
inline module::JointModuleConfig ShippedJoint1(const sim::BenchConfig& bench) {
  return sim::joint_module_config(bench, bench.situations.at("delighting"), 0,
                                  control::ControllerKind::kAdrc);
}

}  // namespace mrm::test

#endif  // MRM_TESTS_SUPPORT_SHIPPED_BENCH_H_

// SPDX-License-Identifier: Apache-2.0
// The family's spring member (config/family/j2_spring.yaml: the 2-joint bench
// with a 1e4 Nm/rad torque sensor that its modules declare) under ADRC in
// every situation: no fault, and the family check's criteria (a)-(d)
// (docs/family-results.md) against baseline-sgn on the same bench and ADRC
// on the rigid bench, run here.
#include <gtest/gtest.h>

#include <map>

#include "bench_config/bench_loader.h"
#include "sim_bus/lockstep_runner.h"

namespace mrm {
namespace {

sim::BenchConfig Load(const char* path) {
  sim::BenchConfig b;
  std::string error;
  EXPECT_TRUE(config::load_bench(path, &b, &error)) << error;
  return b;
}

sim::RunResult RunSituation(const sim::BenchConfig& b, const char* situation,
                            control::ControllerKind k) {
  sim::RunSpec spec;
  spec.bench = &b;
  spec.situation = &b.situations.at(situation);
  spec.controller = k;
  spec.seed = spec.situation->seed;
  return sim::run_lockstep(spec);
}

uint64_t Faults(const sim::RunResult& r) {
  uint64_t n = 0;
  for (const module::ModuleCounters& c : r.modules) n += c.faults;
  return n;
}

TEST(ElasticJoint, SpringMemberPassesTheFamilyCriteriaEverySituation) {
  const sim::BenchConfig spring = Load(MRM_SOURCE_DIR "/config/family/j2_spring.yaml");
  const sim::BenchConfig rigid = Load(MRM_SOURCE_DIR "/config/bench_2joint.yaml");
  ASSERT_EQ(spring.plant.sensor_model, sim::SensorModel::kSpring);
  for (const auto& joints : spring.control) {
    for (const control::JointControlParams& p : joints.second) ASSERT_TRUE(control::is_elastic(p));
  }
  // (d) compares with the rigid bench's largest ADRC quiet max|ev| per joint.
  std::map<int, double> reference;
  for (const char* s : {"delighting", "sadness", "fusion"}) {
    for (const sim::JointMetrics& m :
         RunSituation(rigid, s, control::ControllerKind::kAdrc).joints) {
      reference[m.joint] = std::max(reference[m.joint], m.max_abs_vel_err_quiet_rad_s);
    }
  }
  for (const char* s : {"delighting", "sadness", "fusion"}) {
    const sim::RunResult a = RunSituation(spring, s, control::ControllerKind::kAdrc);
    const sim::RunResult b = RunSituation(spring, s, control::ControllerKind::kBaselineSgn);
    ASSERT_TRUE(a.ok) << a.error;
    EXPECT_EQ(Faults(a), 0u) << s;
    const bool comparable = b.ok && Faults(b) == 0;  // else (b), (c) are VOID
    for (size_t i = 0; i < a.joints.size(); ++i) {
      const sim::JointMetrics& x = a.joints[i];
      SCOPED_TRACE(std::string(s) + " joint " + std::to_string(x.joint));
      EXPECT_LE(x.osc_quiet_rms_rad_s, 2e-3);                                 // (a)
      EXPECT_LE(x.max_abs_vel_err_quiet_rad_s, 2.0 * reference.at(x.joint));  // (d)
      if (!comparable) continue;
      const sim::JointMetrics& y = b.joints[i];
      EXPECT_GE(y.max_abs_vel_err_quiet_rad_s, 3.0 * x.max_abs_vel_err_quiet_rad_s);  // (b1)
      EXPECT_GE(y.torque_tv_nm_s, 3.0 * x.torque_tv_nm_s);                            // (b2)
      EXPECT_LE(x.max_abs_pos_err_rad, y.max_abs_pos_err_rad);                        // (c)
    }
  }
}

}  // namespace
}  // namespace mrm

// SPDX-License-Identifier: Apache-2.0
// The code is not specialised to two joints: the 6-joint chain of
// config/chain_6joint.yaml runs through the same runner, every joint tracks,
// with parallel axes as configured and with alternating axes.
#include <gtest/gtest.h>

#include <cmath>

#include "bench_config/bench_loader.h"
#include "sim_bus/lockstep_runner.h"

namespace mrm {
namespace {

// ADRC on every joint of b tracks every situation for 25 s without a fault.
void every_joint_tracks(const sim::BenchConfig& b) {
  for (const char* s : {"delighting", "sadness", "fusion"}) {
    sim::RunSpec spec;
    spec.bench = &b;
    spec.situation = &b.situations.at(s);
    spec.controller = control::ControllerKind::kAdrc;
    spec.seed = spec.situation->seed;
    spec.duration_s = 25.0;  // past the first events at 20 s
    const sim::RunResult r = sim::run_lockstep(spec);
    ASSERT_TRUE(r.ok) << r.error;
    ASSERT_EQ(r.joints.size(), 6u);
    for (const sim::JointMetrics& m : r.joints) {
      SCOPED_TRACE(std::string(s) + " joint " + std::to_string(m.joint));
      EXPECT_TRUE(std::isfinite(m.rms_vel_err_rad_s));
      // Measured worst max |e| 3.7e-4 rad (sadness, joint 2, alternating
      // axes; 2.5e-4..3.7e-4 over the worst eight), the family's worst over
      // 120 s 9.3e-4; seeded, so a rerun gives the same figures: the bound
      // is room for a changed law, 30x tighter than the 0.03 it was.
      EXPECT_LT(m.max_abs_pos_err_rad, 1e-3);
      // Measured 0 on every joint: no more than one cycle in a thousand.
      EXPECT_LT(m.saturation_fraction, 1e-3);
    }
    for (const module::ModuleCounters& c : r.modules) EXPECT_EQ(c.faults, 0u);
  }
}

sim::BenchConfig chain_6joint() {
  sim::BenchConfig b;
  std::string error;
  EXPECT_TRUE(config::load_bench(MRM_SOURCE_DIR "/config/chain_6joint.yaml", &b, &error)) << error;
  EXPECT_EQ(b.plant.n, 6);
  return b;
}

TEST(SixJointChain, EveryJointTracksEverySituation) {
  const sim::BenchConfig b = chain_6joint();
  ASSERT_EQ(b.plant.n, 6);
  every_joint_tracks(b);
}

// The same modules with alternating axes (joints 2-6 each turned 90 degrees
// from the one before: the plant's general path, with the rotors' velocity
// products and a gravity load that moves between the joints).
TEST(SixJointChain, AlternatingAxesEveryJointTracksEverySituation) {
  sim::BenchConfig b = chain_6joint();
  ASSERT_EQ(b.plant.n, 6);
  for (int i = 1; i < 6; ++i) b.plant.joints[i].axis = sim::JointAxis::kPerpendicular;
  // ROS2's convergence is shown on the parallel chain (tests/sim_bus); the
  // general path keeps the integrator the chain had before, RK4 at 10.
  b.plant.integrator = sim::PlantParams::Integrator::kRk4;
  b.plant.substeps_per_cycle = 10;
  every_joint_tracks(b);
}

}  // namespace
}  // namespace mrm

// SPDX-License-Identifier: Apache-2.0
// The ADRC law on the 2-joint bench when the true friction is not what the
// estimates say (docs/control-law.md step 9, docs/loop-analysis.md "Friction
// that drifts"): true friction 0.5x and 1.6x the controller's estimates (all
// four of bf, fc, fs, ftau, as the family's friction profiles scale them),
// and the bench's own friction ramped 0.5x -> 1.6x and back over the 120 s
// (the plant's friction_scale_* keys). Each run is compared with the nominal
// bench's, same situation, joint and seed.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "bench_config/bench_loader.h"
#include "sim_bus/lockstep_runner.h"

namespace mrm {
namespace {

enum class Friction { kNominal, kHalf, kHigh, kRampUp, kRampDown };

sim::BenchConfig make_bench(Friction f) {
  sim::BenchConfig c;
  std::string error;
  if (!config::load_bench(MRM_SOURCE_DIR "/config/bench_2joint.yaml", &c, &error)) {
    ADD_FAILURE() << error;
  }
  const double scale = (f == Friction::kHalf) ? 0.5 : (f == Friction::kHigh ? 1.6 : 0.0);
  for (int i = 0; i < c.plant.n && scale > 0.0; ++i) {
    const control::JointControlParams& est = c.control.begin()->second[i];
    sim::TrueFriction& t = c.plant.joints[i].friction;
    t.bf_nms_per_rad = scale * est.bf_hat_nms_per_rad;
    t.fc_nm = scale * est.fc_hat_nm;
    t.fs_nm = scale * est.fs_hat_nm;
    t.ftau_s2_per_rad2 = scale * est.ftau_hat_s2_per_rad2;
  }
  if (f == Friction::kRampUp || f == Friction::kRampDown) {
    const bool up = f == Friction::kRampUp;
    c.plant.friction_drift.friction_scale_start = up ? 0.5 : 1.6;
    c.plant.friction_drift.friction_scale_end = up ? 1.6 : 0.5;
    c.plant.friction_drift.friction_ramp_s = 120.0;
  }
  return c;
}

const sim::RunResult& run(Friction f, const std::string& situation) {
  static std::map<int, sim::BenchConfig> benches;
  static std::map<std::string, sim::RunResult> cache;
  const std::string key = std::to_string(static_cast<int>(f)) + "/" + situation;
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  auto b = benches.find(static_cast<int>(f));
  if (b == benches.end()) b = benches.emplace(static_cast<int>(f), make_bench(f)).first;
  sim::RunSpec spec;
  spec.bench = &b->second;
  spec.situation = &b->second.situations.at(situation);
  spec.controller = control::ControllerKind::kAdrc;
  spec.seed = spec.situation->seed;
  return cache[key] = sim::run_lockstep(spec);
}

// Asserts the run's figures against the nominal bench's: max|e| within
// `pos` x, quiet max|edot| within `vel` x, no fault.
void expect_within(Friction f, const std::string& situation, double pos, double vel) {
  const sim::RunResult& nominal = run(Friction::kNominal, situation);
  const sim::RunResult& r = run(f, situation);
  ASSERT_TRUE(nominal.ok) << nominal.error;
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(r.joints.size(), 2u);
  for (size_t j = 0; j < r.joints.size(); ++j) {
    SCOPED_TRACE(situation + ", joint " + std::to_string(j + 1));
    const sim::JointMetrics& a = r.joints[j];
    const sim::JointMetrics& n = nominal.joints[j];
    EXPECT_EQ(r.modules[j].faults, 0u);
    EXPECT_LE(a.max_abs_pos_err_rad, pos * n.max_abs_pos_err_rad)
        << a.max_abs_pos_err_rad << " against nominal " << n.max_abs_pos_err_rad;
    EXPECT_LE(a.max_abs_vel_err_quiet_rad_s, vel * n.max_abs_vel_err_quiet_rad_s)
        << a.max_abs_vel_err_quiet_rad_s << " against nominal " << n.max_abs_vel_err_quiet_rad_s;
  }
}

class FrictionDrift : public ::testing::TestWithParam<const char*> {};

// Half the estimated friction: the law meets the drift bounds (max|e| 2x,
// quiet max|edot| 1.5x the nominal bench's). Before the friction-scale
// observer: 3.7x and 2.3x (sadness, joint 2).
TEST_P(FrictionDrift, HalfTheEstimatedFrictionKeepsTheBenchQuality) {
  expect_within(Friction::kHalf, GetParam(), 2.0, 1.5);
}

// 1.6x the estimates: before, a limit cycle at the Stribeck dip (quiet
// max|edot| 0.016-0.20 rad/s, 10-70x the bench's). Now max|e| within 2x
// (measured 1.1-1.4x); the quiet velocity error within 2.2x (measured
// 1.2-2.1x): the 1.5x bound is not reached on joint 2, where a lightly
// damped ~45 Hz mode rings at the dip (docs/loop-analysis.md).
TEST_P(FrictionDrift, HighFrictionHasNoLimitCycle) {
  expect_within(Friction::kHigh, GetParam(), 2.0, 2.2);
}

// The bench's friction ramped 0.5x -> 1.6x over the run, and back (measured:
// quiet max|edot| 1.0-1.8x, max|e| 0.9-1.94x the nominal's).
TEST_P(FrictionDrift, FrictionRampedOverTheRunKeepsTheBenchQuality) {
  expect_within(Friction::kRampUp, GetParam(), 2.0, 2.2);
  expect_within(Friction::kRampDown, GetParam(), 2.0, 2.2);
}

INSTANTIATE_TEST_SUITE_P(Situations, FrictionDrift,
                         ::testing::Values("delighting", "sadness", "fusion"));

// The open claim (label open, ctest -L open; tests/closed_loop/CMakeLists.txt):
// at 1.6x the estimates the quiet velocity error within 1.5x of the bench's.
// Red today (1.2-2.0x: reversal exits and the Stribeck dip scale with the
// friction's level, docs/loop-analysis.md "Why 1.6x still misses").
class FrictionDriftOpen : public FrictionDrift {};
TEST_P(FrictionDriftOpen, HighFrictionQuietWithinOneAndAHalfBench) {
  expect_within(Friction::kHigh, GetParam(), 2.0, 1.5);
}
INSTANTIATE_TEST_SUITE_P(Situations, FrictionDriftOpen,
                         ::testing::Values("delighting", "sadness", "fusion"));

}  // namespace
}  // namespace mrm

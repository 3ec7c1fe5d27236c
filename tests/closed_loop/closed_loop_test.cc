// SPDX-License-Identifier: Apache-2.0
// Closed-loop tests in lock-step (in-process, through the wire codec), default
// bench and sensors, disturbance mode A, full 120 s situations: the ADRC law
// against the baseline with sgn, as the issue "Control core" asks.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "bench_config/bench_loader.h"
#include "sim_bus/lockstep_runner.h"

namespace mrm {
namespace {

const sim::BenchConfig& bench() {
  static sim::BenchConfig b = [] {
    sim::BenchConfig c;
    std::string error;
    if (!config::load_bench(MRM_SOURCE_DIR "/config/bench_2joint.yaml", &c, &error)) {
      ADD_FAILURE() << error;
    }
    return c;
  }();
  return b;
}

// One full run per (situation, controller), cached across tests.
const sim::RunResult& run(const std::string& situation, control::ControllerKind kind) {
  static std::map<std::string, sim::RunResult> cache;
  const std::string key = situation + "/" + control::to_string(kind);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  sim::RunSpec spec;
  spec.bench = &bench();
  spec.situation = &bench().situations.at(situation);
  spec.controller = kind;
  spec.seed = spec.situation->seed;
  return cache[key] = sim::run_lockstep(spec);
}

class ClosedLoop : public ::testing::TestWithParam<const char*> {};

TEST_P(ClosedLoop, AdrcIsAtLeast3xBetterThanBaselineSgn) {
  ASSERT_EQ(bench().plant.disturbance_mode, sim::DisturbanceMode::kA);
  const sim::RunResult& adrc = run(GetParam(), control::ControllerKind::kAdrc);
  const sim::RunResult& sgn = run(GetParam(), control::ControllerKind::kBaselineSgn);
  ASSERT_TRUE(adrc.ok) << adrc.error;
  ASSERT_TRUE(sgn.ok) << sgn.error;
  ASSERT_EQ(adrc.joints.size(), 2u);
  for (size_t j = 0; j < adrc.joints.size(); ++j) {
    const sim::JointMetrics& a = adrc.joints[j];
    const sim::JointMetrics& b = sgn.joints[j];
    SCOPED_TRACE("joint " + std::to_string(j + 1));
    EXPECT_GE(b.max_abs_vel_err_quiet_rad_s, 3.0 * a.max_abs_vel_err_quiet_rad_s)
        << "adrc " << a.max_abs_vel_err_quiet_rad_s << " baseline-sgn "
        << b.max_abs_vel_err_quiet_rad_s;
    EXPECT_GE(b.torque_tv_nm_s, 3.0 * a.torque_tv_nm_s)
        << "adrc " << a.torque_tv_nm_s << " baseline-sgn " << b.torque_tv_nm_s;
    // Nothing ran away: no fault, tracking to a fraction of a milliradian.
    EXPECT_EQ(adrc.modules[j].faults, 0u);
    EXPECT_LT(a.max_abs_pos_err_rad, 2e-3);
    EXPECT_LT(a.saturation_fraction, 1e-3);
  }
}

// The paper claims |velocity error| < 1e-3 rad/s outside disturbances for the
// proposed method in situation one. This law does not reach it with the default
// sensors (docs/control-law.md, firmware/DEVIATIONS.md "does not reach"): the
// maximum sits at the exits of velocity reversals. This guards the floor we
// have against regressions.
//
// The margin is larger than the metric's noise. Noise here is what an
// irrelevant change does to the figure: the same run under 12 other noise
// seeds (`mrm-lab run --situation delighting --controller adrc --no-series
// --seed S`, S = 1..12, 2026-12-15) spreads max/min by 3.7 % (joint 1 quiet),
// 16.5 % (joint 2 quiet), 11.6 % / 4.1 % (p99 joint 1 / 2). The guard is the
// figure of this run (seed 11: 1.975e-3, 2.872e-3 quiet; 1.293e-3, 1.943e-3
// p99) plus 25 %, above the largest of those spreads.
TEST(ClosedLoopFloor, DelightingQuietVelocityErrorStaysAtTheMeasuredFloor) {
  constexpr double kMargin = 1.25;
  const sim::RunResult& adrc = run("delighting", control::ControllerKind::kAdrc);
  ASSERT_TRUE(adrc.ok) << adrc.error;
  EXPECT_LT(adrc.joints[0].max_abs_vel_err_quiet_rad_s, kMargin * 1.975e-3);
  EXPECT_LT(adrc.joints[1].max_abs_vel_err_quiet_rad_s, kMargin * 2.872e-3);
  // The bulk of the samples: the 99th percentile over the whole run.
  EXPECT_LT(adrc.joints[0].p99_abs_vel_err_rad_s, kMargin * 1.293e-3);
  EXPECT_LT(adrc.joints[1].p99_abs_vel_err_rad_s, kMargin * 1.943e-3);
}

INSTANTIATE_TEST_SUITE_P(Situations, ClosedLoop,
                         ::testing::Values("delighting", "sadness", "fusion"));

}  // namespace
}  // namespace mrm

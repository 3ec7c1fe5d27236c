// Closed-loop tests in lock-step (in-process, through the wire codec), default
// bench and sensors, disturbance mode A, full 120 s situations: the ADRC law
// against the baseline with sgn, as the issue "Control core" asks.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "sim_bus/lockstep_runner.h"
#include "tools/common/config_loader.h"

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
// proposed method in situation one. With the default sensors this law does not
// reach it: the measured floor is about 2e-3 rad/s in the bulk (each 7.7e-6 rad
// encoder count kicks the velocity through the robust terms' damping, which the
// plant's negative Stribeck slope needs) and 4-6e-3 rad/s just outside velocity
// reversals (friction sign change through the torque-feedback loop); see the
// issue note for the measurements. This guards the floor we have against
// regressions, 15 % above the figures measured on 2026-12-12 (4.35e-3, 5.61e-3).
TEST(ClosedLoopFloor, DelightingQuietVelocityErrorStaysAtTheMeasuredFloor) {
  const sim::RunResult& adrc = run("delighting", control::ControllerKind::kAdrc);
  ASSERT_TRUE(adrc.ok) << adrc.error;
  EXPECT_LT(adrc.joints[0].max_abs_vel_err_quiet_rad_s, 1.15 * 4.35e-3);
  EXPECT_LT(adrc.joints[1].max_abs_vel_err_quiet_rad_s, 1.15 * 5.61e-3);
  // The bulk of the quiet samples: the 99th percentile over the whole run.
  EXPECT_LT(adrc.joints[0].p99_abs_vel_err_rad_s, 1.15 * 2.16e-3);
  EXPECT_LT(adrc.joints[1].p99_abs_vel_err_rad_s, 1.15 * 2.21e-3);
}

INSTANTIATE_TEST_SUITE_P(Situations, ClosedLoop,
                         ::testing::Values("delighting", "sadness", "fusion"));

}  // namespace
}  // namespace mrm

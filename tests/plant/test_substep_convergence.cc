// docs/control-law.md's accuracy criterion for the plant: "RK4 or better, with
// substeps small enough that halving them changes no metric of the ADRC runs
// by more than 1 %". Runs config/bench_2joint.yaml's ADRC controller in the
// three situations for their whole 120 s (with every disturbance event:
// delighting's handshakes at 20-28 s and 70-78 s, sadness's taps at 30 s and
// 90 s, fusion's beating from 20 s and the handshake at 60 s) at the
// configured plant.substeps_per_cycle N and at 2N with the configured integrator,
// and compares the metrics; then the configured integrator against RK4 at 10.
// All six runs take a few seconds in RelWithDebInfo, so no shortening.
//
// The velocity-error statistics are not smooth functions of the plant: the
// encoder quantization (7.7e-6 rad, i.e. 7.7e-3 rad/s in one 1 ms difference)
// turns a rounding-level change of the state into a different count now and
// then, and the closed loop's sample path (with its sensor noise) moves on.
// Measured floor: multiplying link 1's mass by 1 + k 1e-12 (k = 1..4), at
// N = 5 and N = 10, with nothing else changed, moves
//   max_abs_vel_err_quiet by up to 13.3 %, p99_abs_vel_err by up to 1.16 %,
//   rms_vel_err by up to 1.12 %,
// while max|e|, rms e and torque TV move by < 0.4 %. No substep count can
// bring a halving below that floor, so those three metrics are held to
// bounds just above it (20 %, 3 %, 3 %); the other four to the 1 % of the
// criterion (saturation_fraction, 0 in these runs, as an absolute 0.01). An
// under-resolved plant is far outside either: N = 3 -> 6 changes rms e by
// 9 %, rms_vel_err by 11 %, p99 by 15 %, the quiet bound by 78 % (checked
// below, so the test is known to catch it).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "sim_bus/lockstep_runner.h"
#include "tools/common/config_loader.h"

namespace mrm::sim {
namespace {

struct Metric {
  const char* name;
  double JointMetrics::*field;
  double tolerance;  // relative, or absolute when the reference value is 0
};

const Metric kMetrics[] = {
    {"max_abs_pos_err_rad", &JointMetrics::max_abs_pos_err_rad, 0.01},
    {"rms_pos_err_rad", &JointMetrics::rms_pos_err_rad, 0.01},
    {"torque_tv_nm_s", &JointMetrics::torque_tv_nm_s, 0.01},
    {"saturation_fraction", &JointMetrics::saturation_fraction, 0.01},
    // Above the encoder-quantization floor (see the top of the file).
    {"max_abs_vel_err_quiet_rad_s", &JointMetrics::max_abs_vel_err_quiet_rad_s, 0.20},
    {"p99_abs_vel_err_rad_s", &JointMetrics::p99_abs_vel_err_rad_s, 0.03},
    {"rms_vel_err_rad_s", &JointMetrics::rms_vel_err_rad_s, 0.03},
};

const BenchConfig& bench() {
  static BenchConfig b = [] {
    BenchConfig c;
    std::string error;
    const bool ok = config::load_bench(MRM_SOURCE_DIR "/config/bench_2joint.yaml", &c, &error);
    EXPECT_TRUE(ok) << error;
    return c;
  }();
  return b;
}

using Integrator = PlantParams::Integrator;

std::vector<JointMetrics> run_adrc(const std::string& situation, int substeps,
                                   Integrator integrator) {
  BenchConfig b = bench();
  b.plant.substeps_per_cycle = substeps;
  b.plant.integrator = integrator;
  RunSpec spec;
  spec.bench = &b;
  spec.situation = &b.situations.at(situation);
  spec.controller = control::ControllerKind::kAdrc;
  spec.seed = spec.situation->seed;  // as mrm-lab runs it
  const RunResult r = run_lockstep(spec);
  EXPECT_TRUE(r.ok) << r.error;
  EXPECT_NEAR(r.simulated_s, spec.situation->duration_s, 1e-9);
  return r.joints;
}

// The largest change of each metric, as a fraction of its tolerance.
double worst_change(const std::vector<JointMetrics>& a, const std::vector<JointMetrics>& b,
                    const Metric& m, bool report) {
  double worst = 0.0;
  for (size_t j = 0; j < a.size() && j < b.size(); ++j) {
    const double va = a[j].*m.field, vb = b[j].*m.field;
    const double change = va == 0.0 ? std::fabs(vb - va) : std::fabs(vb - va) / std::fabs(va);
    if (report) {
      EXPECT_LE(change, m.tolerance)
          << m.name << " of joint " << j + 1 << ": " << va << " -> " << vb;
    }
    worst = std::fmax(worst, change / m.tolerance);
  }
  return worst;
}

class SubstepConvergence : public ::testing::TestWithParam<const char*> {};

TEST_P(SubstepConvergence, HalvingTheSubstepChangesNoMetric) {
  const int n = bench().plant.substeps_per_cycle;
  const Integrator integrator = bench().plant.integrator;
  ASSERT_GE(n, 1);
  const std::vector<JointMetrics> coarse = run_adrc(GetParam(), n, integrator);
  const std::vector<JointMetrics> fine = run_adrc(GetParam(), 2 * n, integrator);
  ASSERT_EQ(coarse.size(), 2u);
  ASSERT_EQ(fine.size(), 2u);
  for (const Metric& m : kMetrics) worst_change(coarse, fine, m, true);
}

INSTANTIATE_TEST_SUITE_P(Situations, SubstepConvergence,
                         ::testing::Values("delighting", "sadness", "fusion"),
                         [](const ::testing::TestParamInfo<const char*>& p) {
                           return std::string(p.param);
                         });

// The bench's integrator at its substeps against the one it replaced, RK4 at 10
// substeps (twice the 5 it ran at, i.e. converged by the test above as it stood):
// the same physics, so no metric may move beyond the floor either.
class IntegratorAgreement : public ::testing::TestWithParam<const char*> {};

TEST_P(IntegratorAgreement, BenchIntegratorMatchesRk4) {
  const std::vector<JointMetrics> bench_run =
      run_adrc(GetParam(), bench().plant.substeps_per_cycle, bench().plant.integrator);
  const std::vector<JointMetrics> rk4 = run_adrc(GetParam(), 10, Integrator::kRk4);
  ASSERT_EQ(bench_run.size(), 2u);
  ASSERT_EQ(rk4.size(), 2u);
  for (const Metric& m : kMetrics) worst_change(rk4, bench_run, m, true);
}

INSTANTIATE_TEST_SUITE_P(Situations, IntegratorAgreement,
                         ::testing::Values("delighting", "sadness", "fusion"),
                         [](const ::testing::TestParamInfo<const char*>& p) {
                           return std::string(p.param);
                         });

// The comparison has teeth: RK4 at 3 substeps (|lambda| dt beyond its stability
// limit in the stiction zone) against 6 fails it.
TEST(SubstepConvergenceSanity, UnderResolvedPlantIsCaught) {
  const std::vector<JointMetrics> coarse = run_adrc("sadness", 3, Integrator::kRk4);
  const std::vector<JointMetrics> fine = run_adrc("sadness", 6, Integrator::kRk4);
  double worst = 0.0;
  for (const Metric& m : kMetrics) worst = std::fmax(worst, worst_change(coarse, fine, m, false));
  EXPECT_GT(worst, 2.0);
}

}  // namespace
}  // namespace mrm::sim

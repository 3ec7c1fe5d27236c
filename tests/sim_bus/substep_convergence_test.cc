// SPDX-License-Identifier: Apache-2.0
// docs/control-law.md's accuracy criterion for the plant: "RK4 or better, with
// substeps small enough that halving them changes no metric of the ADRC runs
// by more than 1 %". Runs the ADRC controller of config/bench_2joint.yaml
// and of config/chain_6joint.yaml in the three situations for their whole 120 s (with every
// disturbance event: delighting's handshakes at 20-28 s and 70-78 s, sadness's taps at 30 s and 90
// s, fusion's beating from 20 s and the handshake at 60 s) at the configured
// plant.substeps_per_cycle N and at 2N with the configured integrator, and compares the metrics;
// then the configured integrator against RK4 (at 10 on the bench, 20 on the chain). The bench's
// runs take a few seconds in RelWithDebInfo, the chain's ~10 s a situation, so no shortening.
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
//
// The 6-joint chain (ROS2 at 3 steps), measured the same way (2026-12-18,
// copies of config/chain_6joint.yaml, `mrm-lab run --situation all
// --controller adrc --no-series`, the largest change over 3 situations x 6
// joints): link 1's mass x (1 + k 1e-12), k = 1..4 at ROS2 4, k = 1, 2 at
// ROS2 3 and at RK4 10, moves max|e| by up to 1.96 %, the quiet bound by 18.1 %,
// p99 by 1.64 %, rms ė by 0.80 %, rms e and torque TV by < 0.4 %. max|e| has
// a floor of its own there (the largest error of 18 joint-runs sits on one
// encoder count more or less), so on the chain it is held to 3 %, the rest to
// the bench's bounds. What the chain's runs showed against those bounds:
// ROS2 3 -> 6 max|e| 0.72 %, rms ė 1.05 %; ROS2 3 against RK4 20 max|e| 1.36 %,
// p99 2.08 %, rms ė 1.24 %; RK4 10 -> 20 max|e| 0.47 %, rms ė 1.09 %; and ROS2 2
// against RK4 20 rms ė 2.65 %, 3.3x its floor, which is why the chain takes 3.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <tuple>
#include <vector>

#include "bench_config/bench_loader.h"
#include "sim_bus/lockstep_runner.h"

namespace mrm::sim {
namespace {

struct Metric {
  const char* name;
  double JointMetrics::*field;
  double tolerance;  // relative, or absolute when the reference value is 0
};

// One bench under test: its file, the tolerance of max|e| (its own floor, see
// the top), and the RK4 substeps of the reference run.
struct Bench {
  const char* name;
  const char* file;
  double max_pos_err_tolerance;
  int rk4_reference_substeps;
};

const Bench kBenches[] = {
    {"bench_2joint", MRM_SOURCE_DIR "/config/bench_2joint.yaml", 0.01, 10},
    {"chain_6joint", MRM_SOURCE_DIR "/config/chain_6joint.yaml", 0.03, 20},
};

const Metric kMetrics[] = {
    {"max_abs_pos_err_rad", &JointMetrics::max_abs_pos_err_rad, 0.01},  // per bench, above
    {"rms_pos_err_rad", &JointMetrics::rms_pos_err_rad, 0.01},
    {"torque_tv_nm_s", &JointMetrics::torque_tv_nm_s, 0.01},
    {"saturation_fraction", &JointMetrics::saturation_fraction, 0.01},
    // Above the encoder-quantization floor (see the top of the file).
    {"max_abs_vel_err_quiet_rad_s", &JointMetrics::max_abs_vel_err_quiet_rad_s, 0.20},
    {"p99_abs_vel_err_rad_s", &JointMetrics::p99_abs_vel_err_rad_s, 0.03},
    {"rms_vel_err_rad_s", &JointMetrics::rms_vel_err_rad_s, 0.03},
};

BenchConfig load(const Bench& which) {
  BenchConfig c;
  std::string error;
  const bool ok = config::load_bench(which.file, &c, &error);
  EXPECT_TRUE(ok) << which.file << ": " << error;
  return c;
}

const BenchConfig& bench() {  // the 2-joint bench
  static const BenchConfig b = load(kBenches[0]);
  return b;
}

using Integrator = PlantParams::Integrator;

std::vector<JointMetrics> run_adrc(const BenchConfig& bench_config, const std::string& situation,
                                   int substeps, Integrator integrator) {
  BenchConfig b = bench_config;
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

double tolerance(const Metric& m, double max_pos_err_tolerance) {
  return m.field == &JointMetrics::max_abs_pos_err_rad ? max_pos_err_tolerance : m.tolerance;
}

// The largest change of each metric, as a fraction of its tolerance.
double worst_change(const std::vector<JointMetrics>& a, const std::vector<JointMetrics>& b,
                    const Metric& m, bool report, double max_pos_err_tolerance = 0.01) {
  const double tol = tolerance(m, max_pos_err_tolerance);
  double worst = 0.0;
  for (size_t j = 0; j < a.size() && j < b.size(); ++j) {
    const double va = a[j].*m.field, vb = b[j].*m.field;
    const double change = va == 0.0 ? std::fabs(vb - va) : std::fabs(vb - va) / std::fabs(va);
    if (report) {
      EXPECT_LE(change, tol) << m.name << " of joint " << j + 1 << ": " << va << " -> " << vb;
    }
    worst = std::fmax(worst, change / tol);
  }
  return worst;
}

// (bench, situation): every bench in every situation.
using Case = std::tuple<int, const char*>;

std::string case_name(const ::testing::TestParamInfo<Case>& p) {
  return std::string(kBenches[std::get<0>(p.param)].name) + "_" + std::get<1>(p.param);
}

const auto kCases = ::testing::Combine(::testing::Range(0, 2),
                                       ::testing::Values("delighting", "sadness", "fusion"));

class SubstepConvergence : public ::testing::TestWithParam<Case> {};

TEST_P(SubstepConvergence, HalvingTheSubstepChangesNoMetric) {
  const Bench& which = kBenches[std::get<0>(GetParam())];
  const BenchConfig b = load(which);
  const int n = b.plant.substeps_per_cycle;
  const Integrator integrator = b.plant.integrator;
  ASSERT_GE(n, 1);
  const std::vector<JointMetrics> coarse = run_adrc(b, std::get<1>(GetParam()), n, integrator);
  const std::vector<JointMetrics> fine = run_adrc(b, std::get<1>(GetParam()), 2 * n, integrator);
  ASSERT_EQ(coarse.size(), static_cast<size_t>(b.plant.n));
  ASSERT_EQ(fine.size(), static_cast<size_t>(b.plant.n));
  for (const Metric& m : kMetrics) worst_change(coarse, fine, m, true, which.max_pos_err_tolerance);
}

INSTANTIATE_TEST_SUITE_P(Situations, SubstepConvergence, kCases, case_name);

// The bench's integrator at its substeps against RK4 at the bench's reference
// substeps: on the 2-joint bench 10, twice the 5 it ran at (converged by the
// test above as it stood); on the chain 20, twice the 10 it ran at. The same
// physics, so no metric may move beyond the floor either.
class IntegratorAgreement : public ::testing::TestWithParam<Case> {};

TEST_P(IntegratorAgreement, BenchIntegratorMatchesRk4) {
  const Bench& which = kBenches[std::get<0>(GetParam())];
  const BenchConfig b = load(which);
  const std::vector<JointMetrics> bench_run =
      run_adrc(b, std::get<1>(GetParam()), b.plant.substeps_per_cycle, b.plant.integrator);
  const std::vector<JointMetrics> rk4 =
      run_adrc(b, std::get<1>(GetParam()), which.rk4_reference_substeps, Integrator::kRk4);
  ASSERT_EQ(bench_run.size(), static_cast<size_t>(b.plant.n));
  ASSERT_EQ(rk4.size(), static_cast<size_t>(b.plant.n));
  for (const Metric& m : kMetrics) {
    worst_change(rk4, bench_run, m, true, which.max_pos_err_tolerance);
  }
}

INSTANTIATE_TEST_SUITE_P(Situations, IntegratorAgreement, kCases, case_name);

// The comparison has teeth: RK4 at 3 substeps (|lambda| dt beyond its stability
// limit in the stiction zone) against 6 fails it.
TEST(SubstepConvergenceSanity, UnderResolvedPlantIsCaught) {
  const std::vector<JointMetrics> coarse = run_adrc(bench(), "sadness", 3, Integrator::kRk4);
  const std::vector<JointMetrics> fine = run_adrc(bench(), "sadness", 6, Integrator::kRk4);
  double worst = 0.0;
  for (const Metric& m : kMetrics) worst = std::fmax(worst, worst_change(coarse, fine, m, false));
  EXPECT_GT(worst, 2.0);
}

}  // namespace
}  // namespace mrm::sim

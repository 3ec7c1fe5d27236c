// SPDX-License-Identifier: Apache-2.0
// Tracking with the identified estimates against tracking with the plant's
// true values as estimates, in every situation, on members of the family:
// the position error (max and rms) of every joint within 1.2x. The gains are
// the bench's own (conditions.yaml); only the four model estimates differ.
#include <gtest/gtest.h>

#include "sim_bus/lockstep_runner.h"
#include "tests/identify/identify_run.h"

namespace mrm {
namespace {

using Estimates = std::vector<std::array<double, 4>>;  // bf, fc, fs, f_tau per joint

sim::BenchConfig with_estimates(sim::BenchConfig b, const Estimates& e) {
  for (auto& [name, joints] : b.control) {
    for (size_t i = 0; i < joints.size(); ++i) {
      joints[i].bf_hat_nms_per_rad = e[i][0];
      joints[i].fc_hat_nm = e[i][1];
      joints[i].fs_hat_nm = e[i][2];
      joints[i].ftau_hat_s2_per_rad2 = e[i][3];
    }
  }
  return b;
}

class Tracking : public ::testing::TestWithParam<const char*> {};

TEST_P(Tracking, IdentifiedEstimatesTrackWithinOnePointTwoOfTheTrueOnes) {
  test::IdentifiedMember m;
  test::identify_member(std::string(MRM_SOURCE_DIR "/config/") + GetParam(), {}, &m);
  ASSERT_FALSE(HasFatalFailure());
  Estimates identified, truth;
  for (int i = 0; i < m.bench.plant.n; ++i) {
    const identify::FrictionFit& f = m.joints[static_cast<size_t>(i)].friction;
    ASSERT_TRUE(m.joints[static_cast<size_t>(i)].ok) << m.joints[static_cast<size_t>(i)].error;
    identified.push_back({f.bf.value, f.fc.value, f.fs.value, f.ftau.value});
    const sim::TrueFriction& t = m.bench.plant.joints[i].friction;
    truth.push_back({t.bf_nms_per_rad, t.fc_nm, t.fs_nm, t.ftau_s2_per_rad2});
  }
  const sim::BenchConfig a = with_estimates(m.bench, identified);
  const sim::BenchConfig b = with_estimates(m.bench, truth);
  for (const auto& [name, sit] : m.bench.situations) {
    sim::RunSpec spec;
    spec.situation = &sit;
    spec.seed = sit.seed;
    spec.bench = &a;
    const sim::RunResult ra = sim::run_lockstep(spec);
    spec.bench = &b;
    const sim::RunResult rb = sim::run_lockstep(spec);
    ASSERT_TRUE(ra.ok && rb.ok);
    for (size_t i = 0; i < ra.joints.size(); ++i) {
      SCOPED_TRACE(name + ", joint " + std::to_string(i + 1));
      EXPECT_LE(ra.joints[i].max_abs_pos_err_rad, 1.2 * rb.joints[i].max_abs_pos_err_rad);
      EXPECT_LE(ra.joints[i].rms_pos_err_rad, 1.2 * rb.joints[i].rms_pos_err_rad);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Members, Tracking,
    ::testing::Values("bench_2joint.yaml", "family/j2_heavy_fric_high.yaml",
                      "family/j3_light_end.yaml"),
    [](const ::testing::TestParamInfo<const char*>& info) {
      std::string out;
      for (char c : std::string(info.param).substr(0, std::string(info.param).find('.')))
        out += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
      return out;
    });

}  // namespace
}  // namespace mrm

// SPDX-License-Identifier: Apache-2.0
// The tuning: the shipped conditions keep the margins as they are; the
// tuned omega0 keeps them on every joint and condition while the next step
// up loses one; robust terms sized from the identification.
#include <gtest/gtest.h>

#include "bench_config/bench_loader.h"
#include "identify/tuning.h"

namespace mrm {
namespace {

using Conditions = std::vector<std::pair<std::string, std::vector<control::JointControlParams>>>;

Conditions shipped() {
  sim::BenchConfig b;
  std::string error;
  EXPECT_TRUE(config::load_bench(MRM_SOURCE_DIR "/config/bench_2joint.yaml", &b, &error)) << error;
  return Conditions(b.control.begin(), b.control.end());
}

TEST(Tuning, TheShippedConditionsKeepTheMargins) {
  std::vector<identify::JointMargin> m;
  EXPECT_EQ(identify::margins_of(shipped(), &m), "");
  EXPECT_EQ(m.size(), 6u);
  for (const auto& j : m) EXPECT_LE(j.worst.spectral_radius, analysis::kMaxSpectralRadius);
}

TEST(Tuning, TheTunedBandwidthIsTheLargestThatKeepsThem) {
  identify::JointIdentification id;
  id.friction.ripple_amplitude = {3e-3, 1e-4};
  id.friction.fc = {0.034, 2e-5};
  id.friction.fs = {0.036, 3e-5};
  const identify::Tuning t = identify::tune(shipped(), {id, id}, true);
  ASSERT_TRUE(t.ok) << t.error;
  EXPECT_NEAR(t.rho_f, 1.2 * 3.1e-3, 1e-12);
  EXPECT_NEAR(t.rho_n, 3e-5, 1e-12);
  EXPECT_GT(t.next_omega0, t.omega0);
  EXPECT_FALSE(t.next_fails.empty());
  Conditions above = shipped();
  for (auto& [name, joints] : above) {
    for (auto& p : joints)
      p.eso_omega0_rad_s = t.next_omega0, p.rho_f_nm = t.rho_f, p.rho_n_nm = t.rho_n;
  }
  std::vector<identify::JointMargin> m;
  EXPECT_NE(identify::margins_of(above, &m), "") << "omega0 " << t.next_omega0;
}

}  // namespace
}  // namespace mrm

// SPDX-License-Identifier: Apache-2.0
// The tuning: the shipped conditions keep the margins as they are; the
// tuned omega0 keeps them on every joint and condition while the next step
// up loses one; robust terms sized from the identification.
#include <gtest/gtest.h>

#include "bench_config/bench_loader.h"
#include "identify/tuning.h"

#include <cmath>

namespace mrm {
namespace {

using Conditions = std::vector<std::pair<std::string, std::vector<control::JointControlParams>>>;

Conditions shipped() {
  sim::BenchConfig b;
  std::string error;
  EXPECT_TRUE(config::load_bench(MRM_SOURCE_DIR "/config/bench_2joint.yaml", &b, &error)) << error;
  return Conditions(b.control.begin(), b.control.end());
}

// What an identification of bench_2joint's module gives the tuning.
identify::JointIdentification identified() {
  identify::JointIdentification id;
  id.friction.ripple_amplitude = {3e-3, 1e-4};
  id.friction.fc = {0.034, 2e-5};
  id.friction.fs = {0.036, 3e-5};
  return id;
}

TEST(Tuning, TheShippedConditionsKeepTheMargins) {
  std::vector<identify::JointMargin> m;
  EXPECT_EQ(identify::margins_of(shipped(), {}, &m), "");
  EXPECT_EQ(m.size(), 6u);
  for (const auto& j : m) EXPECT_LE(j.worst.spectral_radius, analysis::kMaxSpectralRadius);
}

TEST(Tuning, TheTunedBandwidthIsTheLargestThatKeepsThem) {
  identify::JointIdentification id = identified();
  const identify::Tuning t = identify::tune(shipped(), {id, id});
  ASSERT_TRUE(t.ok) << t.error;
  EXPECT_NEAR(t.rho_f, 1.2 * 3.1e-3, 1e-12);
  EXPECT_NEAR(t.rho_n, 2.5e-3, 1e-12);  // the conditions file's, above the intervals
  EXPECT_GT(t.next_omega0, t.omega0);
  EXPECT_FALSE(t.next_fails.empty());
  Conditions above = shipped();
  for (auto& [name, joints] : above) {
    for (auto& p : joints)
      p.eso_omega0_rad_s = t.next_omega0, p.rho_f_nm = t.rho_f, p.rho_n_nm = t.rho_n;
  }
  std::vector<identify::JointMargin> m;
  EXPECT_NE(identify::margins_of(above, {}, &m), "") << "omega0 " << t.next_omega0;
}

// With the sensors' noise the bandwidth stops where a wider observer only
// adds torque ripple: below the margins' bound, and every step either side
// has more noise torque variation.
TEST(Tuning, TheSensorsNoiseStopsTheBandwidthAtItsLeastTorqueRipple) {
  identify::JointIdentification id = identified();
  const identify::Tuning quiet = identify::tune(shipped(), {id, id});
  id.noise.encoder_step_rad = 7.7e-6;
  id.noise.noise = {7.7e-6 / std::sqrt(12.0), 0.01};
  const identify::Tuning t = identify::tune(shipped(), {id, id});
  ASSERT_TRUE(t.ok) << t.error;
  EXPECT_LT(t.omega0, 0.7 * quiet.omega0);
  const auto tv_at = [&](double w0) {
    Conditions c = shipped();
    for (auto& [name, joints] : c) {
      for (auto& p : joints) p.eso_omega0_rad_s = w0, p.rho_f_nm = t.rho_f, p.rho_n_nm = t.rho_n;
    }
    std::vector<identify::JointMargin> m;
    EXPECT_EQ(identify::margins_of(c, {id, id}, &m), "") << "omega0 " << w0;
    double tv = 0.0;
    for (const auto& j : m) tv = std::max(tv, j.noise.torque_tv_nm_s);
    return tv;
  };
  const double at = tv_at(t.omega0);
  EXPECT_GT(at, 0.0);
  EXPECT_LT(at, tv_at(0.9 * t.omega0));
  EXPECT_LT(at, tv_at(1.1 * t.omega0));
}

}  // namespace
}  // namespace mrm

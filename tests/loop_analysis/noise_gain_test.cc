// SPDX-License-Identifier: Apache-2.0
// The noise gain: the Lyapunov solution against a Monte-Carlo run of the
// loop (loop_step itself, its angle read with an error added by shifting the
// state it reads and undoing the plant's carry), and its growth past the
// ESO's knee.
#include "loop_analysis/noise_gain.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "bench_config/bench_loader.h"

namespace mrm::analysis {
namespace {

control::JointControlParams shipped() {
  sim::BenchConfig b;
  std::string error;
  EXPECT_TRUE(config::load_bench(MRM_SOURCE_DIR "/config/bench_2joint.yaml", &b, &error)) << error;
  return b.control.begin()->second.front();
}

// The loop run with an encoder error n on every sample: the law reads
// q + n, the plant moves from q.
TEST(NoiseGain, MatchesAMonteCarloRunOfTheLoop) {
  const control::JointControlParams p = shipped();
  LoopPoint at;
  at.carried_inertia_ratio = 5.0;
  const SensorNoise noise{2.2e-6, 0.0};
  const NoiseGain g = noise_gain(p, at, LawVariant::kFirmware, noise);
  ASSERT_TRUE(g.stable);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, noise.encoder_rms_rad);
  LoopVector x = LoopVector::Zero();
  double s_dtau = 0.0, s_v = 0.0;
  const int warm = 20000, n = 400000;
  for (int k = 0; k < warm + n; ++k) {
    const double e = normal(rng);
    LoopVector read = x;
    read[kQ] += e;
    double tau = 0.0;
    LoopVector next = loop_step(p, at, LawVariant::kFirmware, read, &tau);
    next[kQ] -= e;  // the plant carried the true angle
    if (k >= warm) {
      s_dtau += (tau - x[kTauPrev]) * (tau - x[kTauPrev]);
      s_v += x[kQdot] * x[kQdot];
    }
    x = next;
  }
  EXPECT_NEAR(std::sqrt(s_dtau / n), g.dtorque_rms_nm, 0.03 * g.dtorque_rms_nm);
  EXPECT_NEAR(std::sqrt(s_v / n), g.velocity_rms_rad_s, 0.06 * g.velocity_rms_rad_s);
}

TEST(NoiseGain, AWiderObserverPassesMoreTorqueRipplePastItsKnee) {
  control::JointControlParams p = shipped();
  const SensorNoise noise{7.7e-6 / std::sqrt(12.0), 0.01};
  LoopPoint at;
  at.carried_inertia_ratio = 0.5;
  p.eso_omega0_rad_s = 400.0;
  const double tv400 = noise_gain(p, at, LawVariant::kFirmware, noise).torque_tv_nm_s;
  p.eso_omega0_rad_s = 825.0;
  const double tv825 = noise_gain(p, at, LawVariant::kFirmware, noise).torque_tv_nm_s;
  EXPECT_GT(tv825, 3.0 * tv400);
  // No noise, no ripple.
  EXPECT_EQ(noise_gain(p, at, LawVariant::kFirmware, SensorNoise{}).torque_tv_nm_s, 0.0);
}

}  // namespace
}  // namespace mrm::analysis

// SPDX-License-Identifier: Apache-2.0
// The shipped gains over the friction drift range (loop_analysis/
// friction_drift.h, docs/loop-analysis.md "Friction that drifts"): true
// friction 0.5x-1.6x the estimates, the friction-scale estimate converged or
// 0.1 behind, every carried inertia of the family. Without the observer the
// same range is unstable at the Stribeck dip: the limit cycle the bench
// showed at 1.55x.
#include <gtest/gtest.h>

#include "loop_analysis/friction_drift.h"
#include "tests/support/shipped_bench.h"

namespace mrm::analysis {
namespace {

control::JointControlParams Shipped(const char* condition) {
  sim::BenchConfig bench;
  EXPECT_TRUE(test::LoadShippedBench(&bench));
  return bench.control.at(condition).at(0);
}

TEST(FrictionDriftLoop, ShippedGainsKeepTheMarginsOverTheDriftRange) {
  for (const char* condition : {"one", "two", "three"}) {
    const control::JointControlParams p = Shipped(condition);
    ASSERT_GT(p.friction_scale_gain_per_s, 0.0) << "the observer is on in the shipped gains";
    const WorstCase wc = drift_worst_case(p, DriftRange{});
    EXPECT_LE(wc.spectral_radius, kMaxSpectralRadius) << condition;
    EXPECT_GE(wc.min_damping, kMinDamping)
        << condition << " at M/Jm " << wc.at_damping.carried_inertia_ratio << ", c "
        << wc.at_damping.friction_slope_nms << ", lambda " << wc.at_damping.friction_scale;
  }
}

TEST(FrictionDriftLoop, WithoutTheObserverTheDipIsUnstableAtHighFriction) {
  control::JointControlParams p = Shipped("one");
  p.friction_scale_gain_per_s = 0.0;
  EXPECT_GT(drift_worst_case(p, DriftRange{}).spectral_radius, 1.0);
  // And within the estimates' own +-30 % it holds (the family's margins).
  EXPECT_LE(drift_worst_case(p, DriftRange{0.7, 1.3, 0.0, 60.0}).spectral_radius,
            kMaxSpectralRadius);
}

}  // namespace
}  // namespace mrm::analysis

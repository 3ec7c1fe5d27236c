// SPDX-License-Identifier: Apache-2.0
// The Stribeck fit alone on synthetic blocks drawn from a known model with
// noise: it finds the model, and its intervals cover the truth.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "identify/friction_fit.h"

namespace mrm {
namespace {

TEST(FrictionFit, RecoversAKnownModelWithinItsIntervals) {
  identify::FrictionModel truth;
  truth.bf = 0.02, truth.fc = 0.05, truth.fs = 0.03, truth.ftau = 40.0, truth.vs = 3e-3;
  truth.ripple_sin = 2e-3, truth.ripple_cos = -1e-3, truth.ripple_k = 4.0, truth.offset = 2e-4;
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 2e-5);
  std::vector<identify::SteadyBlock> blocks;
  for (int l = 0; l < 10; ++l) {
    const double v = 0.003 * std::pow(1.5 / 0.003, l / 9.0);
    for (double dir : {1.0, -1.0}) {
      for (int b = 0; b < 40; ++b) {
        const double q = -0.5 + b / 40.0;
        blocks.push_back({dir * v, q, truth.at(dir * v, q) + noise(rng)});
      }
    }
  }
  const identify::FrictionFit f = identify::fit_friction(blocks);
  ASSERT_TRUE(f.ok) << f.error;
  auto covers = [](const identify::Estimate& e, double t) {
    return std::fabs(e.value - t) <= std::fmax(e.ci95, 1e-12) * 1.5;
  };
  EXPECT_TRUE(covers(f.bf, truth.bf)) << f.bf.value << " +- " << f.bf.ci95;
  EXPECT_TRUE(covers(f.fc, truth.fc)) << f.fc.value << " +- " << f.fc.ci95;
  EXPECT_TRUE(covers(f.fs, truth.fs)) << f.fs.value << " +- " << f.fs.ci95;
  EXPECT_TRUE(covers(f.ftau, truth.ftau)) << f.ftau.value << " +- " << f.ftau.ci95;
  EXPECT_TRUE(covers(f.vs, truth.vs)) << f.vs.value << " +- " << f.vs.ci95;
  EXPECT_TRUE(covers(f.offset, truth.offset)) << f.offset.value << " +- " << f.offset.ci95;
  EXPECT_LT(std::fabs(f.ftau.value / truth.ftau - 1.0), 0.02);
}

TEST(FrictionFit, TooFewBlocksAreRefused) {
  const identify::FrictionFit f = identify::fit_friction({{0.1, 0.0, 0.05}});
  EXPECT_FALSE(f.ok);
  EXPECT_NE(f.error.find("too few constant-velocity samples"), std::string::npos) << f.error;
}

}  // namespace
}  // namespace mrm

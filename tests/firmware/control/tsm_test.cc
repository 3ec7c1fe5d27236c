// SPDX-License-Identifier: Apache-2.0
// terminal_sliding_mode.h: the nonsingular TSM term (docs/control-law.md step 2)
// and the sliding surface, against hand-computed values.
#include "firmware/control/terminal_sliding_mode.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace mrm::control {
namespace {

constexpr double kR = 0.6;  // q/p = 3/5 (Table 1)
constexpr double kDelta = 1e-3;
// l1 = (2 - r) delta^(r-1) = 1.4 * 10^1.2, l2 = (r - 1) delta^(r-2) = -0.4 * 10^4.2
constexpr double kL1 = 22.1885046944555888;
constexpr double kL2 = -6339.57276984445394;

TEST(Tsm, PowerLawAboveDelta) {
  const TsmTerm t = tsm_term(0.01, kR, kDelta);
  EXPECT_DOUBLE_EQ(t.g, 0.0630957344480193249);      // 0.01^0.6 = 10^-1.2
  EXPECT_DOUBLE_EQ(t.g_prime, 3.78574406688115950);  // 0.6 * 0.01^-0.4 = 0.6 * 10^0.8
}

TEST(Tsm, OddSymmetricValueEvenSlope) {
  for (double e : {0.01, 0.5, 2e-3, 5e-4, 1e-6, 1e3}) {
    const TsmTerm p = tsm_term(e, kR, kDelta);
    const TsmTerm n = tsm_term(-e, kR, kDelta);
    EXPECT_EQ(n.g, -p.g) << e;
    EXPECT_EQ(n.g_prime, p.g_prime) << e;
    EXPECT_GT(p.g, 0.0) << e;
    EXPECT_GT(p.g_prime, 0.0) << e;
  }
  const TsmTerm n = tsm_term(-0.01, kR, kDelta);
  EXPECT_DOUBLE_EQ(n.g, -0.0630957344480193249);
  EXPECT_DOUBLE_EQ(n.g_prime, 3.78574406688115950);
}

TEST(Tsm, PolynomialBlendInsideDelta) {
  // e = 5e-4: g = l1 e + l2 e^2, g' = l1 + 2 l2 e.
  const TsmTerm t = tsm_term(5e-4, kR, kDelta);
  EXPECT_NEAR(t.g, 0.00950935915476668091, 1e-15);
  EXPECT_NEAR(t.g_prime, 15.8489319246111349, 1e-12);
  EXPECT_NEAR(t.g, kL1 * 5e-4 + kL2 * 25e-8, 1e-15);
}

TEST(Tsm, FiniteAndContinuousAtZero) {
  const TsmTerm t = tsm_term(0.0, kR, kDelta);
  EXPECT_EQ(t.g, 0.0);
  EXPECT_NEAR(t.g_prime, kL1, 1e-12);
  // Continuity: a tiny error gives a tiny g, slope stays l1.
  const TsmTerm tiny = tsm_term(1e-12, kR, kDelta);
  EXPECT_NEAR(tiny.g, kL1 * 1e-12 + kL2 * 1e-24, 1e-25);
  EXPECT_NEAR(tiny.g_prime, kL1, 1e-6);
}

TEST(Tsm, C1ContinuousAtDelta) {
  // delta^r = 10^-1.8, r delta^(r-1) = 0.6 * 10^1.2
  const double g_at = 0.0158489319246111349;
  const double gp_at = 9.50935915476668091;
  for (double sign : {1.0, -1.0}) {
    const double inside = sign * std::nextafter(kDelta, 0.0);
    const double outside = sign * std::nextafter(kDelta, 1.0);
    const TsmTerm a = tsm_term(inside, kR, kDelta);
    const TsmTerm b = tsm_term(outside, kR, kDelta);
    EXPECT_NEAR(a.g, sign * g_at, 1e-9 * g_at);
    EXPECT_NEAR(b.g, sign * g_at, 1e-9 * g_at);
    EXPECT_NEAR(a.g_prime, gp_at, 1e-9 * gp_at);
    EXPECT_NEAR(b.g_prime, gp_at, 1e-9 * gp_at);
    EXPECT_NEAR(a.g, b.g, 1e-9 * g_at);
    EXPECT_NEAR(a.g_prime, b.g_prime, 1e-9 * gp_at);
  }
  // Slightly wider: left/right limits over +/- 1e-9 relative.
  const TsmTerm l = tsm_term(kDelta * (1.0 - 1e-9), kR, kDelta);
  const TsmTerm r = tsm_term(kDelta * (1.0 + 1e-9), kR, kDelta);
  EXPECT_NEAR(l.g, r.g, 1e-8 * g_at);
  EXPECT_NEAR(l.g_prime, r.g_prime, 1e-8 * gp_at);
}

TEST(Tsm, NoNanOrInfAnywhere) {
  const double denorm = std::numeric_limits<double>::denorm_min();
  for (double e : {0.0, -0.0, 1e-300, -1e-300, kDelta, -kDelta, 1e3, -1e3, denorm, -denorm,
                   4.9e-320, -4.9e-320, 1e-3 + 1e-18, 1e6}) {
    const TsmTerm t = tsm_term(e, kR, kDelta);
    EXPECT_TRUE(std::isfinite(t.g)) << e;
    EXPECT_TRUE(std::isfinite(t.g_prime)) << e;
    EXPECT_GT(t.g_prime, 0.0) << e;
  }
  // Large errors: |e|^0.6 and 0.6 |e|^-0.4.
  const TsmTerm big = tsm_term(-1e3, kR, kDelta);
  EXPECT_DOUBLE_EQ(big.g, -63.0957344480193249);               // 10^1.8
  EXPECT_DOUBLE_EQ(big.g_prime, 0.6 * 0.0630957344480193249);  // 0.6 * 10^-1.2
}

TEST(Tsm, SlidingSurface) {
  // s = edot + eta e + beta g
  EXPECT_DOUBLE_EQ(sliding_surface(0.01, 0.02, 5.0, 1.2, 0.0630957344480193249),
                   0.02 + 0.05 + 1.2 * 0.0630957344480193249);
  EXPECT_DOUBLE_EQ(sliding_surface(-0.002, 0.1, 5.0, 1.2, -0.5), 0.1 - 0.01 - 0.6);
  EXPECT_EQ(sliding_surface(0.0, 0.0, 5.0, 1.2, 0.0), 0.0);
}

}  // namespace
}  // namespace mrm::control
